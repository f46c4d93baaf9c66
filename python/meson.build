# The Python package of liberd (import name `erd`), built by meson-python.
#
# liberd itself is the subproject `liberd`: in a git checkout
# subprojects/liberd is a symbolic link to the repository root, whose
# meson.build, when it is a subproject, builds only the static library; in an
# sdist the dist script below has replaced the link by a copy of the library's
# sources. So the C library is compiled in, from the same build description as
# everything else, and the extension links nothing at run time but libc (and
# libpng/libtiff when they were found).
project('liberd-python', 'c',
  version: '0.1.0', # == ERD_VERSION_STRING (tests/test_api.py checks it)
  license: 'MIT',
  meson_version: '>=1.1',
  default_options: ['c_std=c99', 'warning_level=2', 'buildtype=release', 'b_ndebug=if-release'])

py = import('python').find_installation(pure: false)
cc = meson.get_compiler('c')

liberd_proj = subproject('liberd')
liberd_dep = liberd_proj.get_variable('liberd_static_dep')

# Only PyInit__erd leaves the extension: liberd's erd_* symbols stay inside,
# so a system liberd.so loaded in the same process can never interpose them.
ext_link_args = cc.get_supported_link_arguments(['-Wl,--exclude-libs,ALL'])

py.extension_module('_erd', 'src/_erd.c',
  dependencies: [liberd_dep, py.dependency()],
  link_args: ext_link_args,
  install: true,
  subdir: 'erd')

py.install_sources('erd/__init__.py', 'erd/__init__.pyi', 'erd/py.typed',
  subdir: 'erd')

# sdist: replace the symbolic links that point out of python/ by the files.
meson.add_dist_script(py, files('tools/dist_materialise.py'))
