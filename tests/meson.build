# The test programs are compiled without optimisation: their own code is
# assertions and small reference computations, and the library they test is
# built as configured. It cuts the test programs' compile time by about four
# (gcc 12: the five largest test files, 4.7 s at -O2, 1.2 s at -O0), the
# larger part of a clean build.
test_build_options = ['optimization=0']

subdir('unit')
subdir('abi')
subdir('decoder')
subdir('edges')
test('exports-only-erd', find_program('check_exports.sh'),
  args: [liberd.get_shared_lib()], suite: 'abi')
subdir('tools')
subdir('cgal')
subdir('fuzz')
