decoder_sources += files('alloc.c', 'buffer.c', 'status.c', 'vec.c', 'versioned.c', 'threads.c',
  'file_write.c', 'replace_file.c')

