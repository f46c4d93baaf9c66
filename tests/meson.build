subdir('unit')
subdir('abi')
subdir('decoder')
subdir('edges')
test('exports-only-erd', find_program('check_exports.sh'),
  args: [liberd.get_shared_lib()], suite: 'abi')
subdir('tools')
subdir('cgal')
subdir('fuzz')
