# Tools link the shared library, so they can only use the exported API.
# cli_io.c writes outputs through the library's own replace-file code
# (lib/util/replace_file.c: plain POSIX, no liberd types), compiled in here
# because the tools' signal handler needs its temporary paths; batches of
# inputs run on the library's thread helper (lib/util/threads.c, the same).
cli_lib = static_library('erdcli',
  ['cli.c', 'cli_io.c', '../lib/util/replace_file.c', '../lib/util/threads.c'],
  include_directories: include_directories('../lib', '..'),
  dependencies: [liberd_dep, m_dep] + (have_threads ? [threads_dep] : []))
cli_dep = declare_dependency(link_with: cli_lib,
  dependencies: [liberd_dep] + (have_threads ? [threads_dep] : []),
  include_directories: include_directories('.', '../lib'))

tool_names = [
  'erd-compare',
  'erd-decode',
  'erd-encode',
  'erd-info',
]
tool_exes = {}
foreach t : tool_names
  tool_exes += {t: executable(t, t + '.c', dependencies: [cli_dep, m_dep], install: true)}
endforeach

# Man pages: each tool prints its own (--man) from the table that also
# writes its --help, so the two never disagree.
man_pages = []
if meson.can_run_host_binaries()
  foreach t : tool_names
    man_pages += custom_target(t + '.1', output: t + '.1', command: [tool_exes[t], '--man'],
      capture: true, install: true, install_dir: get_option('mandir') / 'man1')
  endforeach
endif

# erd-bench: one executable, one source per subcommand in bench/ (append to
# bench_sources), plus the optional C++ file with the CGAL timings.
bench_sources = ['erd-bench.c', 'bench/bench_util.c', 'bench/bench_cdt.c']
bench_sources += ['bench/bench_raster.c', 'bench/raster_ref.c']
bench_c_args = ['-D_POSIX_C_SOURCE=200809L']
bench_sources += 'bench/bench_table2.c'
bench_sources += 'bench/bench_rd.c'
bench_sources += ['bench/bench_decode.c', 'bench/bench_decoders.c']
bench_sources += 'bench/bench_scale.c'
bench_sources += 'bench/bench_encode.c'
bench_c_args += '-DERD_SHARED_IMAGES_DEFAULT="' + shared_images + '"'
if have_cgal
  bench_sources += 'bench/cgal_timing.cpp'
  bench_c_args += '-DERD_BENCH_HAVE_CGAL=1'
endif
erd_bench = executable('erd-bench', bench_sources,
  c_args: bench_c_args,
  cpp_args: ['-DCGAL_NDEBUG', '-DNDEBUG'],
  dependencies: [cli_dep, m_dep, cgal_dep],
  override_options: ['cpp_std=c++17'],
  install: false)
