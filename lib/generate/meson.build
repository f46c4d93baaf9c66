# Mesh generation: point selection and the erd_generate pipeline.
encoder_sources += files('options.c', 'sample.c', 'grid_search.c', 'refine.c', 'decimate.c',
  'generate.c')
