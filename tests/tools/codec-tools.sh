#!/bin/sh
# End-to-end test of erd-encode, erd-decode and erd-info: encode -> decode ->
# compare on the sample photo and on a synthetic cartoon, stdin/stdout with
# "-", option errors, and "tool: file: reason" messages with exit codes.
# usage: codec-tools.sh BUILD_TOOLS_DIR SAMPLE.png
set -u
bin=$1 sample=$2
enc=$bin/erd-encode dec=$bin/erd-decode info=$bin/erd-info cmp=$bin/erd-compare
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0 passes=0
ok() { passes=$((passes + 1)); echo "ok: $1"; }
bad() { fails=$((fails + 1)); echo "FAIL: $1"; }
run() { name=$1; shift; if "$@" >"$tmp/out" 2>"$tmp/err"; then ok "$name"; else bad "$name (exit $?)"; cat "$tmp/err"; fi; }

# psnr_at_least NAME A B MIN: erd-compare's PSNR of B against A is >= MIN dB.
psnr_at_least() {
  p=$("$cmp" "$2" "$3" | sed -n 's/^psnr \([0-9.]*\|inf\) dB$/\1/p')
  # an exact model (inf) passes any bound
  if [ "$p" = inf ] || { [ -n "$p" ] && awk "BEGIN{exit !($p >= $4)}"; }; then ok "$1: psnr $p dB"; else bad "$1: psnr '$p' < $4"; fi
}

# A synthetic cartoon: two flat regions split by a diagonal edge, 96 x 64.
awk 'BEGIN{w=96;h=64;print "P2";print w" "h;print 255;
  for(y=0;y<h;y++){l="";for(x=0;x<w;x++){v=(x+y/2<60)?40:200;l=l" "v};print l}}' >"$tmp/cartoon.pgm"

run "encode sample at 2%" "$enc" "$sample" -o "$tmp/cam.erd" -d 2 -v
grep -q '^bits_per_vertex ' "$tmp/err" && grep -q '^psnr ' "$tmp/err" && ok "-v prints figures" || bad "-v output: $(cat "$tmp/err")"
run "decode sample to png" "$dec" "$tmp/cam.erd" -o "$tmp/cam.png" --mesh-svg "$tmp/cam.svg" --svg-image --error-image "$sample" "$tmp/err.png"
psnr_at_least "sample round trip" "$sample" "$tmp/cam.png" 25
grep -q '<svg' "$tmp/cam.svg" && grep -q 'data:image/png;base64,' "$tmp/cam.svg" && ok "svg with image" || bad "svg"
[ -s "$tmp/err.png" ] && ok "error image written" || bad "error image"
run "info" "$info" "$tmp/cam.erd"
grep -q '^width 512$' "$tmp/out" && grep -q '^vertices 5243$' "$tmp/out" && ok "info fields" || bad "info: $(head -5 "$tmp/out")"

run "encode cartoon -n 60" "$enc" "$tmp/cartoon.pgm" -o "$tmp/c.erd" -n 60 --method paper
run "decode cartoon to tif" "$dec" "$tmp/c.erd" -o "$tmp/c.tif"
psnr_at_least "cartoon round trip" "$tmp/cartoon.pgm" "$tmp/c.tif" 24
run "encode erded" "$enc" "$tmp/cartoon.pgm" -o "$tmp/c2.erd" -d 5 --method erded
run "encode --step auto" "$enc" "$tmp/cartoon.pgm" -o "$tmp/c3.erd" -d 5 --step auto -v
grep -q '^value_step ' "$tmp/err" && ok "auto step reported" || bad "auto step: $(cat "$tmp/err")"
run "decode quantised" "$dec" "$tmp/c3.erd" -o "$tmp/c3.pgm"
run "encode --step 1 --set" "$enc" "$tmp/cartoon.pgm" -o "$tmp/c4.erd" -d 5 --step 1 --set ed_refine_passes=0 --set edge_high=0.1 -v
grep -q '^value_step 1$' "$tmp/err" && ok "exact values on request" || bad "step 1: $(cat "$tmp/err")"

# stdin and stdout; the decoded image equals the one from files.
if "$enc" - -o - -n 60 --method paper <"$tmp/cartoon.pgm" | "$dec" - -o - >"$tmp/c-pipe.pgm" 2>"$tmp/err"; then
  "$dec" "$tmp/c.erd" -o "$tmp/c.pgm"
  cmp -s "$tmp/c-pipe.pgm" "$tmp/c.pgm" && ok "pipe equals files" || bad "pipe output differs"
else bad "pipe"; cat "$tmp/err"; fi

# Errors: message "tool: file: reason", exit 1; usage errors exit 2.
expect_rc() { name=$1 want=$2; shift 2; "$@" >/dev/null 2>"$tmp/err"; rc=$?; [ "$rc" -eq "$want" ] && ok "$name: exit $rc" || { bad "$name: exit $rc, expected $want"; cat "$tmp/err"; }; }
expect_rc "unknown --set option" 2 "$enc" "$tmp/cartoon.pgm" -o "$tmp/x.erd" --set no_such_option=1
expect_rc "--set value out of range" 2 "$enc" "$tmp/cartoon.pgm" -o "$tmp/x.erd" --set edge_high=7
expect_rc "--step above 2^bits" 2 "$enc" "$tmp/cartoon.pgm" -o "$tmp/x.erd" --step 300
printf 'garbage' >"$tmp/junk.erd"
expect_rc "decode junk" 1 "$dec" "$tmp/junk.erd" -o "$tmp/x.png"
case $(cat "$tmp/err") in "erd-decode: $tmp/junk.erd: "*) ok "junk message" ;; *) bad "junk message: $(cat "$tmp/err")" ;; esac
head -c 100 "$tmp/cam.erd" >"$tmp/cut.erd"
expect_rc "decode truncated" 1 "$dec" "$tmp/cut.erd" -o "$tmp/x.png"
expect_rc "info truncated" 1 "$info" "$tmp/cut.erd"
expect_rc "encode missing" 1 "$enc" "$tmp/nope.png" -o "$tmp/x.erd"
expect_rc "encode no -o" 2 "$enc" "$sample"
expect_rc "encode -n and -d" 2 "$enc" "$sample" -o "$tmp/x.erd" -n 10 -d 2
expect_rc "encode bad method" 2 "$enc" "$sample" -o "$tmp/x.erd" --method nope
expect_rc "decode bad extension" 2 "$dec" "$tmp/cam.erd" -o "$tmp/x.jpg"
# Colour: encoded in its channels, decoded in them; --grey gives its luma.
awk 'BEGIN{w=24;h=16;print "P3";print w" "h;print 255;
  for(y=0;y<h;y++)for(x=0;x<w;x++)print (x<12?200:10)" "(y<8?30:220)" "90}' >"$tmp/colour.ppm"
run "encode colour" "$enc" "$tmp/colour.ppm" -o "$tmp/colour.erd" -d 5
"$info" "$tmp/colour.erd" | grep -q '^channels 3$' && ok "colour file has 3 channels" ||
  bad "colour channels: $("$info" "$tmp/colour.erd" | grep channels)"
run "decode colour" "$dec" "$tmp/colour.erd" -o "$tmp/colour-out.ppm"
[ "$(head -c 2 "$tmp/colour-out.ppm")" = "P6" ] && ok "colour decodes to P6" || bad "colour output format"
"$dec" "$tmp/colour.erd" -o - | head -c 2 | grep -q P6 && ok "colour stream is P6" || bad "colour stream"
"$cmp" "$tmp/colour.ppm" "$tmp/colour-out.ppm" | grep -q 'rgb_psnr' && ok "compare colour" ||
  bad "compare colour: $("$cmp" "$tmp/colour.ppm" "$tmp/colour-out.ppm")"
expect_rc "decode colour to pgm" 1 "$dec" "$tmp/colour.erd" -o "$tmp/colour-out.pgm"
case $(cat "$tmp/err") in *"--format png|tif|ppm"*) ok "colour pgm message" ;;
  *) bad "colour pgm message: $(cat "$tmp/err")" ;; esac
run "encode colour --grey" "$enc" "$tmp/colour.ppm" -o "$tmp/grey.erd" --grey -d 5
"$info" "$tmp/grey.erd" | grep -q '^channels 1$' && ok "--grey file has 1 channel" || bad "--grey channels"
run "decode colour with error image" "$dec" "$tmp/colour.erd" --error-image "$tmp/colour.ppm" "$tmp/err.png"
# A batch encodes its images several at a time: the same files as one at a time.
mkdir "$tmp/bj1" "$tmp/bj2"
run "batch -j 1" "$enc" "$sample" "$tmp/colour.ppm" "$tmp/cartoon.pgm" -O "$tmp/bj1" -d 3 -j 1
run "batch -j 2" "$enc" "$sample" "$tmp/colour.ppm" "$tmp/cartoon.pgm" -O "$tmp/bj2" -d 3 -j 2
for f in camera colour cartoon; do
  cmp -s "$tmp/bj1/$f.erd" "$tmp/bj2/$f.erd" && ok "batch $f.erd the same for -j 1 and 2" ||
    bad "batch $f.erd differs between -j 1 and 2"
done
for t in "$enc" "$dec" "$info"; do
  "$t" --help | grep -q '^usage:' && ok "$(basename "$t") --help" || bad "$(basename "$t") --help"
  "$t" --version | grep -q 'liberd' && ok "$(basename "$t") --version" || bad "$(basename "$t") --version"
done

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
