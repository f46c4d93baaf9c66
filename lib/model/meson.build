# The ERD model: the mesh and its wedges, pixel ownership, the rasteriser,
# the exact error, and the density grid a mesh's points may come from.
decoder_sources += files('mesh.c', 'colour.c', 'wedges.c', 'span.c', 'raster.c', 'raster_scaled.c', 'mesh_metrics.c',
  'density_grid.c')
