# What the .erd writer and reader share, all normative: the adaptive models
# and the arithmetic decoder, binarisation, context modelling, the value
# predictor, the grid dither and the CRC.
decoder_sources += files('rangecoder.c', 'binarise.c', 'contexts.c', 'value_predict.c',
  'grid_dither.c', 'crc32.c')
