# Image analysis: one line per file so that parallel additions merge trivially.
lib_sources += files('mmsodd.c')
lib_sources += files('errdiff.c')
lib_sources += files('gauss.c', 'canny.c', 'thinning.c', 'chains.c', 'side.c')
lib_sources += files('polyline.c', 'pslg.c', 'pslg_check.c', 'edges.c')
lib_sources += files('segdist.c')
lib_sources += files('grid_dither.c')
