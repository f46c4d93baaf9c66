# One Check executable per module. Add a module by appending its name: the
# source is test_<name>.c (plus any extra files listed in unit_extra).
check_dep = dependency('check', version: '>=0.15', required: get_option('tests'))

unit_tests = [
  'util',
  'image',
  'coder',
  'codec',
  'density',
  'raster',
  'model',
  'predicates',
  'cdt',
  'edges',
  'generate',
  'segdist',
  'points',
]
unit_extra = {}
unit_extra += {'codec': ['meshgen.c', 'sha256.c']}
unit_extra += {'raster': ['model_testmesh.c'], 'model': ['model_testmesh.c']}

if check_dep.found()
  testutil = static_library('testutil', 'testutil.c',
    dependencies: [check_dep, liberd_internal_dep])
  test_env = environment()
  test_env.set('ERD_SHARED_IMAGES', shared_images)
  test_env.set('ERD_SOURCE_ROOT', meson.project_source_root())
  test_env.set('CK_DEFAULT_TIMEOUT', '120')
  foreach name : unit_tests
    exe = executable('test_' + name, ['test_' + name + '.c'] + unit_extra.get(name, []),
      c_args: ['-D_POSIX_C_SOURCE=200809L'],
      link_with: testutil,
      dependencies: [check_dep, liberd_internal_dep])
    test(name, exe, env: test_env, suite: 'unit', timeout: 600)
  endforeach
endif
