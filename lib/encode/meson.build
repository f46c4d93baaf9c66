encoder_sources += files('range_encoder.c', 'polyline_split.c', 'payload_write.c',
  'container_write.c', 'rate.c')
