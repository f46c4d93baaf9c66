# Mesh generation: options, point selection (error diffusion; greedy
# insertion and thinning; the per-byte choice between them) and the
# erd_generate pipeline.
encoder_sources += files('options.c', 'sample.c', 'grid_search.c', 'refine.c', 'decimate.c',
  'border.c', 'iheap.c', 'gstate.c', 'greedy.c', 'thin.c', 'choose.c', 'colour.c', 'value_rdo.c', 'generate.c')
