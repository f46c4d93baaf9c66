# The decoder-only library (suite 'decoder'): it links alone, decodes every
# golden vector to its listed raster, and none of its objects includes an
# encoder-side header.
if have_decoder_library
  decoder_exe = executable('decode_vectors', 'decode_vectors.c', '../unit/sha256.c',
    override_options: test_build_options,
    include_directories: [public_inc, include_directories('../unit')],
    link_with: liberd_decoder.get_shared_lib())
  test('decoder-vectors', decoder_exe,
    args: [meson.project_source_root() / 'formats' / 'vectors'], suite: 'decoder')
  ninja_prog = find_program('ninja', 'samu', required: false)
  nm_dec = find_program('nm', required: false)
  if ninja_prog.found() and nm_dec.found()
    test('decoder-closure', find_program('check_decoder.py'),
      args: [ninja_prog.full_path(), meson.project_build_root(), meson.project_source_root(),
             nm_dec.full_path(), liberd_decoder.get_shared_lib(), liberd.get_shared_lib()]
            + decoder_sources,
      depends: [liberd_decoder.get_shared_lib(), liberd.get_shared_lib()], suite: 'decoder')
  endif
endif
