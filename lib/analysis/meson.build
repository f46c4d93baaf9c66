# Image analysis: the edge detector and its polylines, the MMSODD density
# and error diffusion.
encoder_sources += files('mmsodd.c', 'errdiff.c', 'gauss.c', 'canny.c', 'thinning.c',
  'edge_chains.c', 'side.c', 'polyline.c', 'pslg.c', 'pslg_check.c', 'edges.c', 'segdist.c')
