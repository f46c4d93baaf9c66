# Mesh generators: one line per file.
lib_sources += files('sample.c')
lib_sources += files('generate.c')
lib_sources += files('refine.c')
lib_sources += files('decimate.c')
lib_sources += files('greedy.c')
