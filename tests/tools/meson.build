# End-to-end tests of the command-line tools (they need PNG for the sample).
if get_option('tools') and png_dep.found()
  flip_pixel = executable('flip_pixel', 'flip_pixel.c', dependencies: liberd_dep,
    override_options: test_build_options)
  test('erd-compare', find_program('erd-compare.sh'),
    args: [tool_exes['erd-compare'], flip_pixel,
           meson.project_source_root() / 'tests' / 'data' / 'camera.png'],
    suite: 'tools')
  test('codec-tools', find_program('codec-tools.sh'), args: [meson.project_build_root() / 'tools', meson.project_source_root() / 'tests' / 'data' / 'camera.png'], depends: [tool_exes['erd-encode'], tool_exes['erd-decode'], tool_exes['erd-info'], tool_exes['erd-compare']], suite: 'tools', timeout: 300)
  test('safety', find_program('safety.sh'),
    args: [meson.project_build_root() / 'tools', meson.project_source_root() / 'tests' / 'data' / 'camera.png',
           find_program('pngraw.py').full_path(), meson.project_source_root() / 'formats' / 'vectors'],
    depends: [tool_exes['erd-encode'], tool_exes['erd-decode'], tool_exes['erd-info'],
              tool_exes['erd-compare'], erd_bench],
    suite: 'tools', timeout: 300)
  test('bench-smoke', find_program('bench-smoke.sh'), args: [erd_bench, meson.project_source_root()],
    suite: 'tools', timeout: 120)
endif
