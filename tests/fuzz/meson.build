# Fuzzing. Every harness is replayed over its committed corpus under plain
# `meson test` (suite 'fuzz'); with -Dfuzz=enabled and clang, libFuzzer
# binaries (fuzz_<name>) are built too, against a copy of the library
# compiled with coverage instrumentation and ASan/UBSan.
fuzz_harnesses = ['decode', 'payload', 'image', 'roundtrip', 'generate']
corpus_root = meson.current_source_dir() / 'corpus'

foreach h : fuzz_harnesses
  replay = executable('replay_' + h, ['fuzz_' + h + '.c', 'replay.c'],
    override_options: test_build_options,
    c_args: ['-D_POSIX_C_SOURCE=200809L'],
    dependencies: liberd_internal_dep)
  test('replay-' + h, replay, args: [corpus_root / h], suite: 'fuzz', timeout: 300)
endforeach

if get_option('fuzz').enabled()
  if cc.get_id() != 'clang'
    error('-Dfuzz=enabled needs clang (CC=clang)')
  endif
  fuzz_flags = ['-fsanitize=fuzzer-no-link,address,undefined', '-fno-sanitize-recover=undefined',
    '-fno-omit-frame-pointer']
  fuzz_lib = static_library('erd_fuzz', lib_sources,
    c_args: lib_c_args + fuzz_flags,
    include_directories: [public_inc, private_inc],
    dependencies: [m_dep, png_dep, tiff_dep])
  foreach h : fuzz_harnesses
    executable('fuzz_' + h, 'fuzz_' + h + '.c',
      c_args: fuzz_flags,
      link_args: ['-fsanitize=fuzzer,address,undefined'],
      link_with: fuzz_lib,
      include_directories: public_inc,
      dependencies: [m_dep, png_dep, tiff_dep])
  endforeach
endif
