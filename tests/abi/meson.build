# Public-header hygiene, installed-consumer and ABI-baseline tests (suite
# 'abi'). The scripts find the headers at run time, so a new include/erd/*.h
# is covered without any edit here.
abi_inc = meson.project_source_root() / 'include'
check_headers = find_program('check_headers.py')
nm_prog = find_program('nm', required: false)
liberd_so = liberd.get_shared_lib()

test('header-docs-selftest', check_headers, args: ['selftest', '-'], suite: 'abi')
test('header-docs', check_headers, args: ['docs', abi_inc], suite: 'abi')
test('header-c99', check_headers, args: ['c', abi_inc] + cc.cmd_array(), suite: 'abi')
if add_languages('cpp', required: false, native: false) and nm_prog.found()
  test('header-cxx', check_headers,
    args: ['cxx', abi_inc, nm_prog.full_path()] + meson.get_compiler('cpp').cmd_array(), suite: 'abi')
endif
if nm_prog.found()
  test('header-exports', check_headers, args: ['exports', abi_inc, nm_prog.full_path(), liberd_so],
    suite: 'abi')
endif

# Install into a temporary DESTDIR and build a consumer with pkg-config only.
# `meson install --no-rebuild` needs every installed target built first.
meson_prog = find_program('meson', required: false)
if meson_prog.found()
  install_deps = [liberd_so, liberd.get_static_lib()]
  if get_option('tools')
    foreach _name, exe : tool_exes
      install_deps += exe
    endforeach
    install_deps += man_pages
  endif
  test('installed-consumer', find_program('install_consumer.py'),
    args: [meson_prog.full_path(), meson.project_build_root(), files('consumer.c'),
           meson.project_version(), get_option('b_sanitize')] + cc.cmd_array(),
    depends: install_deps, suite: 'abi', timeout: 120)
endif

# abidiff against the committed baseline; how to refresh it: abi_check.py.
abi_check = find_program('abi_check.py')
abi_args = [meson.project_source_root() / 'abi' / 'liberd.abi',
            meson.project_source_root() / 'abi' / 'liberd.suppr', abi_inc, liberd_so]
test('abi-baseline', abi_check, args: ['check'] + abi_args, suite: 'abi')
run_target('abi-baseline', command: [abi_check, 'update'] + abi_args)
