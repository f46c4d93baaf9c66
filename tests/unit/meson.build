# One Check executable per module. Add a module by appending its name: the
# source is test_<name>.c (plus any extra files listed in unit_extra).
check_dep = dependency('check', version: '>=0.15', required: get_option('tests'))

unit_tests = [
  'util',
  'image',
  'image_colour',
  'coder',
  'codec',
  'frozen',
  'density',
  'raster',
  'model',
  'predicates',
  'cdt',
  'edges',
  'generate',
  'segdist',
  'threads',
  'points',
  'rate',
  'colour',
]
unit_extra = {}
unit_extra += {'codec': ['meshgen.c', 'sha256.c', 'vectors.c'], 'frozen': ['sha256.c']}
unit_extra += {'raster': ['model_testmesh.c'], 'model': ['model_testmesh.c']}
unit_deps = {'threads': [dependency('threads')]}
# Suites with cases that need the benchmark images (testutil.h,
# tu_images_case): those cases run as '<name>-images', which meson reports
# as skipped, with the reason, when the images are absent.
image_suites = ['image', 'codec', 'edges', 'generate', 'rate', 'points']

if check_dep.found()
  testutil = static_library('testutil', 'testutil.c',
    dependencies: [check_dep, liberd_internal_dep], override_options: test_build_options)
  test_vars = {'ERD_SHARED_IMAGES': shared_images,
               'ERD_SOURCE_ROOT': meson.project_source_root(),
               'CK_DEFAULT_TIMEOUT': '120'}
  test_env = environment(test_vars)
  images_env = environment(test_vars + {'ERD_TEST_IMAGES': '1'})
  foreach name : unit_tests
    exe = executable('test_' + name, ['test_' + name + '.c'] + unit_extra.get(name, []),
      c_args: ['-D_POSIX_C_SOURCE=200809L'],
      link_with: testutil,
      dependencies: [check_dep, liberd_internal_dep] + unit_deps.get(name, []),
      override_options: test_build_options)
    test(name, exe, env: test_env, suite: 'unit', timeout: 600)
    if name in image_suites
      test(name + '-images', exe, env: images_env, suite: ['unit', 'images'], timeout: 900)
    endif
  endforeach
  # The raster tests once more on the renderer's portable path (what a
  # machine without SSE2 runs): raster.c compiled into the test with
  # ERDP_RASTER_PORTABLE, so its symbols come from this copy and the
  # archive's raster.o is never linked in.
  exe = executable('test_raster_portable',
    ['test_raster.c', 'model_testmesh.c', meson.project_source_root() / 'lib/model/raster.c'],
    c_args: ['-D_POSIX_C_SOURCE=200809L', '-DERDP_RASTER_PORTABLE'],
    link_with: testutil,
    dependencies: [check_dep, liberd_internal_dep], override_options: test_build_options)
  test('raster-portable', exe, env: test_env, suite: 'unit', timeout: 600)
  # Every allocation through the caller's allocator: the library's calls to
  # malloc, calloc and realloc are wrapped and counted (GNU ld and lld).
  wrap_args = ['-Wl,--wrap=malloc', '-Wl,--wrap=calloc', '-Wl,--wrap=realloc']
  if cc.has_multi_link_arguments(wrap_args)
    exe = executable('test_alloc', 'test_alloc.c',
      c_args: ['-D_POSIX_C_SOURCE=200809L'],
      link_args: wrap_args,
      link_with: testutil,
      dependencies: [check_dep, liberd_internal_dep], override_options: test_build_options)
    test('alloc', exe, env: test_env, suite: 'unit', timeout: 600)
  endif
endif
