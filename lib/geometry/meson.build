decoder_sources += files('predicates.c', 'cdt.c', 'cdt_locate.c', 'cdt_insert.c', 'cdt_order.c', 'cdt_sorted.c',
  'cdt_constraint.c', 'cdt_validate.c')
# Vertex removal serves the encoder's thinning only.
encoder_sources += files('cdt_remove.c')
