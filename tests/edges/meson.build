# edges-probe: debugging/measurement aid for the edge stage (internal API;
# not a test, not installed). See the comment at the top of edges_probe.c.
if png_dep.found()
  executable('edges-probe', 'edges_probe.c',
    c_args: ['-D_POSIX_C_SOURCE=200809L'],
    dependencies: [liberd_internal_dep], override_options: test_build_options)
endif
executable('edges-mesh', 'edges_mesh.c',
  c_args: ['-D_POSIX_C_SOURCE=200809L'],
  dependencies: [liberd_internal_dep], override_options: test_build_options)
