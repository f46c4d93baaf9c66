decoder_sources += files('payload_read.c', 'container_read.c')
