project('liberd', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>=1.0',
  default_options: ['c_std=c99', 'warning_level=3', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
so_version = '0'

m_dep = cc.find_library('m', required: false)
png_dep = dependency('libpng', required: get_option('png'))
tiff_dep = dependency('libtiff-4', required: get_option('tiff'))
# POSIX threads for the `threads` option of the generator; without them
# every task runs in the caller's thread, with the same results.
threads_dep = dependency('threads', required: get_option('threads'))
have_threads = threads_dep.found() and cc.has_header('pthread.h')

conf = configuration_data()
conf.set10('ERD_HAVE_PNG', png_dep.found())
conf.set10('ERD_HAVE_TIFF', tiff_dep.found())
conf.set10('ERD_HAVE_THREADS', have_threads)
configure_file(output: 'erd_config.h', configuration: conf)

# Floating point is used only in encoder-side analysis; keep it reproducible.
lib_c_args = ['-DERD_BUILDING_LIBRARY'] + cc.get_supported_arguments(['-ffp-contract=off'])

public_inc = include_directories('include')
private_inc = include_directories('lib', '.')

subdir('lib')

map_file = files('lib/liberd.map')
map_arg = '-Wl,--version-script=' + meson.current_source_dir() / 'lib/liberd.map'
lib_link_args = cc.has_link_argument(map_arg) ? [map_arg] : []

lib_deps = [m_dep, png_dep, tiff_dep] + (have_threads ? [threads_dep] : [])

# Embedded as a subproject (the Python package, python/, builds liberd so):
# the static library alone, position-independent, for linking into another
# shared object; no shared libraries, tools, tests, headers or pkg-config.
if meson.is_subproject()
  liberd_static = static_library('erd', lib_sources,
    c_args: lib_c_args,
    include_directories: [public_inc, private_inc],
    dependencies: lib_deps,
    gnu_symbol_visibility: 'hidden',
    pic: true,
    install: false)
  liberd_static_dep = declare_dependency(link_with: liberd_static,
    include_directories: public_inc, dependencies: lib_deps)
  meson.override_dependency('liberd-static', liberd_static_dep)
  subdir_done()
endif

liberd = both_libraries('erd', lib_sources,
  c_args: lib_c_args,
  include_directories: [public_inc, private_inc],
  dependencies: lib_deps,
  gnu_symbol_visibility: 'hidden',
  link_args: lib_link_args,
  link_depends: map_file,
  version: meson.project_version(),
  soversion: so_version,
  install: true)

# The decoder alone (liberd-decoder): decode, mesh queries, rendering, image
# writing. The same header; the encoder's functions are simply absent. It is
# linked from liberd's own objects of those sources (compiled once).
have_decoder_library = get_option('decoder_library')
if have_decoder_library
  liberd_decoder = both_libraries('erd-decoder',
    objects: liberd.get_shared_lib().extract_objects(decoder_sources),
    dependencies: [m_dep, png_dep, tiff_dep],
    gnu_symbol_visibility: 'hidden',
    link_args: lib_link_args + cc.get_supported_link_arguments(['-Wl,--no-undefined']),
    link_depends: map_file,
    version: meson.project_version(),
    soversion: so_version,
    install: true)
endif

# Public use (tools, FFI-like consumers): the shared library, public header only.
liberd_dep = declare_dependency(link_with: liberd.get_shared_lib(),
  include_directories: public_inc)
meson.override_dependency('liberd', liberd_dep)

# Unit tests may reach internal (erdp_) functions: link the static library.
liberd_internal_dep = declare_dependency(link_with: liberd.get_static_lib(),
  include_directories: [public_inc, private_inc],
  dependencies: lib_deps)

install_headers('include/erd.h')
# file(1) magic for .erd files: file -m $datadir/liberd/erd.magic F.erd
install_data('formats/erd.magic', install_dir: get_option('datadir') / 'liberd')
install_subdir('include/erd', install_dir: get_option('includedir'))

pkg = import('pkgconfig')
pkg.generate(liberd.get_shared_lib(),
  name: 'liberd',
  description: 'ERD triangle-mesh image models: CDT, mesh generation, rasteriser and .erd codec',
  filebase: 'liberd')
if have_decoder_library
  pkg.generate(liberd_decoder.get_shared_lib(),
    name: 'liberd-decoder',
    description: 'The .erd decoder of liberd alone: decode, mesh queries, rendering, image writing',
    filebase: 'liberd-decoder')
endif

# Benchmark images (not part of the project: tests that need them skip
# without them). This is the one place that knows the default folder.
shared_images = get_option('shared_images')
if shared_images == ''
  shared_images = meson.current_source_dir() / '..' / 'shared' / 'images'
endif
configure_file(output: 'shared-images-dir', command: ['echo', shared_images], capture: true)

# Optional C++ parts: the CGAL cross-check test and erd-bench's CGAL column.
# CGAL is header-only but needs GMP and MPFR at link time.
have_cgal = false
cgal_dep = dependency('', required: false)
if not get_option('cgal').disabled()
  if add_languages('cpp', required: get_option('cgal'), native: false)
    cpp = meson.get_compiler('cpp')
    gmp_dep = dependency('gmp', required: get_option('cgal'))
    mpfr_dep = dependency('mpfr', required: get_option('cgal'))
    if gmp_dep.found() and mpfr_dep.found()
      if cpp.has_header('CGAL/Constrained_Delaunay_triangulation_2.h', required: get_option('cgal'))
        have_cgal = true
        # EPICK's interval filters need the rounding mode respected (CGAL's own
        # build adds this flag for GCC). -g0: debug info for CGAL's templates
        # costs a quarter of the compile time of these test-only units.
        cgal_dep = declare_dependency(dependencies: [gmp_dep, mpfr_dep],
          compile_args: cpp.get_supported_arguments(['-frounding-math', '-g0']))
      endif
    endif
  endif
endif

if get_option('tools')
  subdir('tools')
endif
subdir('tests')
