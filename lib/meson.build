# One folder per pipeline stage; each appends its files to a source list.
# The decoder's side (decoder_sources) builds alone as liberd-decoder; the
# encoder's side (encoder_sources) adds image input, analysis, point
# selection, wedge-value fitting and the .erd writer.
decoder_sources = []
encoder_sources = []
subdir('util')
subdir('image')
subdir('geometry')
subdir('model')
subdir('codec')
subdir('decode')
subdir('analysis')
subdir('fit')
subdir('generate')
subdir('encode')
lib_sources = decoder_sources + encoder_sources
