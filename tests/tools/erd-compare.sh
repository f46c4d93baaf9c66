#!/bin/sh
# End-to-end test of erd-compare: output format, exit codes, messages.
# usage: erd-compare.sh ERD_COMPARE FLIP_PIXEL SAMPLE.png
set -u
tool=$1 flip=$2 sample=$3
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0 passes=0
ok() { passes=$((passes + 1)); echo "ok: $1"; }
bad() { fails=$((fails + 1)); echo "FAIL: $1"; }

# expect NAME WANT_STATUS WANT_STDOUT ARGS...: run the tool, compare.
expect() {
  name=$1 want_rc=$2 want_out=$3; shift 3
  out=$("$tool" "$@" 2>"$tmp/err"); rc=$?
  if [ "$rc" -ne "$want_rc" ]; then bad "$name: exit $rc, expected $want_rc"; cat "$tmp/err"; return; fi
  if [ "$out" != "$want_out" ]; then bad "$name: stdout was [$out], expected [$want_out]"; return; fi
  ok "$name"
}

# expect_error NAME FILE ARGS...: non-zero exit, one stderr line naming FILE.
expect_error() {
  name=$1 file=$2; shift 2
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
  lines=$(wc -l <"$tmp/err")
  if [ "$rc" -eq 0 ]; then bad "$name: exit 0"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines stderr lines"; cat "$tmp/err"; return; fi
  case $(cat "$tmp/err") in
    "erd-compare: $file: "*) ok "$name: $(cat "$tmp/err")" ;;
    *) bad "$name: message [$(cat "$tmp/err")] does not start with 'erd-compare: $file: '" ;;
  esac
  [ -s "$tmp/out" ] && bad "$name: printed on stdout"
}

"$flip" "$sample" "$tmp/flipped.png" || { echo "FAIL: flip_pixel"; exit 1; }
printf 'P2\n2 2\n255\n0 1 2 3\n' >"$tmp/a.pgm"
printf 'P2\n2 2\n255\n0 1 2 13\n' >"$tmp/b.pgm"      # se 100, mse 25, psnr 10log10(65025/25)
printf 'P2\n3 2\n255\n0 0 0 0 0 0\n' >"$tmp/wide.pgm"
printf 'P2\n2 2\n4095\n0 1 2 3\n' >"$tmp/deep.pgm"
printf 'not an image\n' >"$tmp/junk.png"

expect "identical" 0 "psnr inf dB
mse 0.000000
max_error 0" "$sample" "$sample"
expect "one flipped pixel" 0 "psnr 66.19 dB
mse 0.015625
max_error 64" "$sample" "$tmp/flipped.png"
expect "hand-computed PGM" 0 "psnr 34.15 dB
mse 25.000000
max_error 10" "$tmp/a.pgm" "$tmp/b.pgm"
expect "files after --" 0 "psnr inf dB
mse 0.000000
max_error 0" -- "$tmp/a.pgm" "$tmp/a.pgm"
printf 'P3\n2 1\n255\n10 20 30 40 50 60\n' >"$tmp/a.ppm"
printf 'P3\n2 1\n255\n13 20 30 40 54 60\n' >"$tmp/b.ppm"  # channel se 9, 16, 0; luma 19 19, 49 51
expect "hand-computed RGB" 0 "psnr 41.93 dB
mse 4.166667
max_error 4
rgb_psnr 41.93 dB
luma_psnr 45.12 dB" "$tmp/a.ppm" "$tmp/b.ppm"
expect "RGB per channel" 0 "psnr 41.93 dB
mse 4.166667
max_error 4
rgb_psnr 41.93 dB
luma_psnr 45.12 dB
channel r psnr 41.60 dB mse 4.500000 max_error 3
channel g psnr 39.10 dB mse 8.000000 max_error 4
channel b psnr inf dB mse 0.000000 max_error 0" -v "$tmp/a.ppm" "$tmp/b.ppm"
expect "RGB as grey" 0 "psnr 45.12 dB
mse 2.000000
max_error 2" --grey "$tmp/a.ppm" "$tmp/b.ppm"
printf 'P2\n2 1\n255\n1 2\n' >"$tmp/line.pgm"
expect_error "colour against grey" "$tmp/b.ppm" "$tmp/line.pgm" "$tmp/b.ppm"
expect_error "missing file" "$tmp/missing.png" "$sample" "$tmp/missing.png"
expect_error "not an image" "$tmp/junk.png" "$tmp/junk.png" "$sample"
expect_error "different size" "$tmp/wide.pgm" "$tmp/a.pgm" "$tmp/wide.pgm"
expect_error "different depth" "$tmp/deep.pgm" "$tmp/a.pgm" "$tmp/deep.pgm"

"$tool" --help >"$tmp/out" 2>&1 && grep -q '^usage: erd-compare' "$tmp/out" && ok "--help" || bad "--help"
v=$("$tool" --version) && case $v in "erd-compare (liberd "*")") ok "--version: $v" ;; *) bad "--version: $v" ;; esac
"$tool" "$sample" >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] && ok "one argument is a usage error" || bad "one argument: exit $rc, expected 2"
"$tool" --bogus "$sample" "$sample" >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] && ok "unknown option is a usage error" || bad "unknown option: exit $rc"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
