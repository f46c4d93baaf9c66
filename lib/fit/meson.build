# Wedge-value fitting (erd_mesh_fit): the three methods and their shared
# per-face moments and sparse solver.
encoder_sources += files('fit.c', 'fit_moments.c', 'fit_sparse.c', 'fit_face_ls.c',
  'fit_joint_ls.c', 'fit_line_search.c')
