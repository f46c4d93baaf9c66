# Mesh generators: one line per file.
lib_sources += files('sample.c')
lib_sources += files('generate.c')
lib_sources += files('refine.c')
lib_sources += files('decimate.c')
lib_sources += files('greedy.c')
lib_sources += files('gstate.c')
lib_sources += files('thin.c')
lib_sources += files('iheap.c')
