#!/bin/sh
# End-to-end checks of issue 15's cases: the tools never destroy a file
# (same file as the input, a failed write, a signal, a wrong-sized
# original), write standard high-bit PNGs, refuse absurd headers fast, and
# behave alike (exit codes, "tool: file: reason", "-", devices, option
# forms, several inputs, --help and --man).
# usage: safety.sh BUILD_TOOLS_DIR SAMPLE.png PNGRAW.py VECTORS_DIR
set -u
bin=$1 sample=$2 pngraw=$3 vectors=$4
enc=$bin/erd-encode dec=$bin/erd-decode info=$bin/erd-info cmp=$bin/erd-compare
bench=$bin/erd-bench
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0 passes=0
ok() { passes=$((passes + 1)); echo "ok: $1"; }
bad() { fails=$((fails + 1)); echo "FAIL: $1"; }

# expect NAME RC MESSAGE_PREFIX CMD...: exit status RC, and (when the prefix
# is not empty) exactly one stderr line that starts with it.
expect() {
  name=$1 want=$2 prefix=$3; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
  if [ "$rc" -ne "$want" ]; then bad "$name: exit $rc, expected $want: $(cat "$tmp/err")"; return; fi
  if [ -n "$prefix" ]; then
    lines=$(wc -l <"$tmp/err")
    case $(cat "$tmp/err") in
      "$prefix"*) [ "$lines" -eq 1 ] && ok "$name: $(cat "$tmp/err")" || bad "$name: $lines lines: $(cat "$tmp/err")" ;;
      *) bad "$name: message [$(cat "$tmp/err")] does not start with [$prefix]" ;;
    esac
  else
    ok "$name"
  fi
}
# no_temporaries NAME DIR: no temporary file (".NAME.XXXX.tmp") is left in DIR.
no_temporaries() {
  if ls -A "$2" | grep -q '\.tmp$'; then bad "$1: temporary left: $(ls -A "$2" | grep '\.tmp$')"
  else ok "$1: no temporary file left"; fi
}

cp "$sample" "$tmp/mylena.png"
"$enc" "$sample" -o "$tmp/cam.erd" -d 2 || { echo "FAIL: setup encode"; exit 1; }

# ---------------------------------------------------------------- data loss
# The output is the input itself: refused before anything is read.
cp "$tmp/mylena.png" "$tmp/orig.png"
expect "encode onto its input" 1 "erd-encode: $tmp/mylena.png: " "$enc" "$tmp/mylena.png" -o "$tmp/mylena.png"
cmp -s "$tmp/mylena.png" "$tmp/orig.png" && ok "the input is intact" || bad "the input was changed"
ln "$tmp/mylena.png" "$tmp/hardlink.png"
ln -s mylena.png "$tmp/symlink.png"
expect "encode onto a hard link of its input" 1 "erd-encode: $tmp/hardlink.png: " "$enc" "$tmp/mylena.png" -o "$tmp/hardlink.png"
expect "encode onto a symbolic link to its input" 1 "erd-encode: $tmp/symlink.png: " "$enc" "$tmp/mylena.png" -o "$tmp/symlink.png"
expect "stdin onto its file" 1 "erd-encode: $tmp/mylena.png: " sh -c "\"$enc\" - -o \"$tmp/mylena.png\" <\"$tmp/mylena.png\""
cp "$tmp/cam.erd" "$tmp/cam-copy.erd"
expect "decode onto its input" 1 "erd-decode: $tmp/cam-copy.erd: " "$dec" "$tmp/cam-copy.erd" -o "$tmp/cam-copy.erd" -f png
expect "error image onto the original" 1 "erd-decode: $tmp/mylena.png: " "$dec" "$tmp/cam.erd" --error-image "$tmp/mylena.png" "$tmp/mylena.png"
cmp -s "$tmp/mylena.png" "$tmp/orig.png" && cmp -s "$tmp/cam.erd" "$tmp/cam-copy.erd" && ok "inputs intact" || bad "an input was changed"

# A failed write (the file size limit of `ulimit -f 2`) leaves nothing, and
# an old file as it was.
mkdir "$tmp/w"
printf 'old contents\n' >"$tmp/w/old.png"
for case in "erd-encode:efbig.erd:$enc $sample -o" "erd-decode:efbig.png:$dec $tmp/cam.erd -o" \
            "erd-decode:efbig.tif:$dec $tmp/cam.erd -o" "erd-decode:old.png:$dec $tmp/cam.erd -o"; do
  tool=${case%%:*} rest=${case#*:} file=${rest%%:*} cmdl=${rest#*:}
  (ulimit -f 2; exec $cmdl "$tmp/w/$file") >/dev/null 2>"$tmp/err"; rc=$?
  case $(cat "$tmp/err") in
    "$tool: $tmp/w/$file: write error: File too large") [ "$rc" -eq 1 ] && ok "$tool $file under ulimit -f: exit 1, one line" || bad "$tool $file: exit $rc" ;;
    *) bad "$tool $file under ulimit -f: exit $rc: $(cat "$tmp/err")" ;;
  esac
done
[ ! -e "$tmp/w/efbig.erd" ] && [ ! -e "$tmp/w/efbig.png" ] && [ ! -e "$tmp/w/efbig.tif" ] \
  && ok "no partial file" || bad "partial file left: $(ls -l "$tmp/w")"
[ "$(cat "$tmp/w/old.png")" = "old contents" ] && ok "the old file is intact" || bad "the old file was destroyed"
no_temporaries "ulimit -f" "$tmp/w"

# A signal while writing: the decoder has written its image's temporary file
# and blocks opening the SVG output, a FIFO no one reads. SIGTERM removes
# the temporary file; the image is not created.
mkdir "$tmp/s"
if mkfifo "$tmp/s/fifo.svg" 2>/dev/null; then
  "$dec" "$tmp/cam.erd" -o "$tmp/s/x.png" --mesh-svg "$tmp/s/fifo.svg" 2>/dev/null &
  pid=$!
  i=0
  while [ $i -lt 100 ] && ! ls -A "$tmp/s" | grep -q '\.tmp$'; do sleep 0.1; i=$((i + 1)); done
  if ls -A "$tmp/s" | grep -q '\.tmp$'; then
    kill -TERM $pid; wait $pid; rc=$?
    [ "$rc" -eq 143 ] && ok "SIGTERM ends the decoder (exit $rc)" || bad "SIGTERM: exit $rc"
    [ ! -e "$tmp/s/x.png" ] && ok "SIGTERM: no output" || bad "SIGTERM: x.png exists"
    no_temporaries "SIGTERM" "$tmp/s"
  else
    kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
    bad "SIGTERM: the temporary file never appeared"
  fi
else
  echo "skip: mkfifo unavailable"
fi

# An original of the wrong size: the error is the reason, and no output is
# written at all.
awk 'BEGIN{print "P2";print "30 20";print 255;for(i=0;i<600;i++)print 7}' >"$tmp/small.pgm"
expect "error image, wrong-sized original" 1 "erd-decode: $tmp/small.pgm: sizes differ: 512x512 and 30x20" \
  "$dec" "$tmp/cam.erd" -o "$tmp/x.png" --error-image "$tmp/small.pgm" "$tmp/e.png"
[ ! -e "$tmp/x.png" ] && [ ! -e "$tmp/e.png" ] && ok "wrong-sized original: nothing written" || bad "outputs written"

# ------------------------------------------------------ conformance, limits
# 12-bit output: a 16-bit PNG whose samples span the full range, sBIT 12;
# the same inside --svg-image; read back exactly.
"$dec" "$vectors/v4-64x48-12bit.erd" -o "$tmp/v4.png" --mesh-svg "$tmp/v4.svg" --svg-image -o "$tmp/v4.png"
"$dec" "$vectors/v4-64x48-12bit.erd" -o "$tmp/v4.pgm"
for f in "$tmp/v4.png" "--svg $tmp/v4.svg"; do
  set -- $("$pngraw" $f)   # depth D sbit S max M
  [ "$2" -eq 16 ] && [ "$4" -eq 12 ] && [ "$6" -gt 4095 ] && ok "12-bit PNG scaled ($f): $*" || bad "12-bit PNG ($f): $*"
done
out=$("$cmp" "$tmp/v4.pgm" "$tmp/v4.png") && [ "$(echo "$out" | head -1)" = "psnr inf dB" ] \
  && ok "scaled PNG reads back exactly" || bad "scaled PNG round trip: $out"

# A 69-byte PNG claiming 16000 x 16000 at 16 bits: refused at once.
"$pngraw" --claim "$tmp/claim.png"
[ "$(wc -c <"$tmp/claim.png")" -eq 69 ] && ok "claim.png is 69 bytes" || bad "claim.png: $(wc -c <"$tmp/claim.png") bytes"
expect "16000x16000 claim" 1 "erd-encode: $tmp/claim.png: malformed" "$enc" "$tmp/claim.png" -o "$tmp/claim.erd"
grep -q 'truncated' "$tmp/err" && ok "claim: says truncated" || bad "claim: $(cat "$tmp/err")"
expect "--max-bytes below the image" 1 "erd-encode: $sample: " "$enc" "$sample" -o "$tmp/x.erd" --max-bytes 100k
expect "--max-pixels below the image" 1 "erd-encode: $sample: " "$enc" "$sample" -o "$tmp/x.erd" --max-pixels 1000
expect "--max-bytes raised" 0 "" "$enc" "$sample" -o "$tmp/x.erd" --max-bytes 2G
expect "--max-bytes malformed" 2 "erd-encode: --max-bytes 12q: " "$enc" "$sample" -o "$tmp/x.erd" --max-bytes 12q

# ------------------------------------------------------------ consistency
for n in 0 1 3 262145; do
  expect "-n $n is a usage error" 2 "erd-encode: -n $n: " "$enc" "$sample" -o "$tmp/x.erd" -n $n
done
expect "--step above 2^bits" 2 "erd-encode: --step 300: " "$enc" "$sample" -o "$tmp/x.erd" --step 300
mkdir "$tmp/dir"
expect "encode a directory" 1 "erd-encode: $tmp/dir: Is a directory" "$enc" "$tmp/dir" -o "$tmp/x.erd"
expect "compare a directory" 1 "erd-compare: $tmp/dir: Is a directory" "$cmp" "$tmp/dir" "$sample"
expect "decode a directory" 1 "erd-decode: $tmp/dir: Is a directory" "$dec" "$tmp/dir" -o "$tmp/x.png"
expect "info of a directory" 1 "erd-info: $tmp/dir: Is a directory" "$info" "$tmp/dir"
expect "missing input" 1 "erd-encode: $tmp/nope.png: No such file or directory" "$enc" "$tmp/nope.png" -o "$tmp/x.erd"
out=$("$cmp" - "$sample" <"$sample") && [ "$(echo "$out" | head -1)" = "psnr inf dB" ] \
  && ok "erd-compare reads - from stdin" || bad "erd-compare -: $out"
expect "erd-compare - -" 2 "erd-compare: -: " "$cmp" - - <"$sample"
expect "decode to /dev/null" 0 "" "$dec" "$tmp/cam.erd" -o /dev/null
expect "decode to /dev/null as PNG" 0 "" "$dec" "$tmp/cam.erd" -o /dev/null --format png
expect "encode to /dev/null" 0 "" "$enc" "$sample" -o /dev/null
[ -c /dev/null ] && ok "/dev/null is still a device" || bad "/dev/null was replaced"
expect "--error-scale alone" 2 "erd-decode: --error-scale: " "$dec" "$tmp/cam.erd" -o "$tmp/x.png" --error-scale 4
expect "--svg-image alone" 2 "erd-decode: --svg-image: " "$dec" "$tmp/cam.erd" -o "$tmp/x.png" --svg-image
expect "unknown extension" 2 "erd-decode: $tmp/x.jpg: " "$dec" "$tmp/cam.erd" -o "$tmp/x.jpg"
expect "unknown extension with --format" 0 "" "$dec" "$tmp/cam.erd" -o "$tmp/x.jpg" --format pgm
expect "--mesh-svg without -o" 0 "" "$dec" "$tmp/cam.erd" --mesh-svg "$tmp/only.svg"
[ -s "$tmp/only.svg" ] && ok "svg written alone" || bad "svg alone"
"$dec" --help | head -2 | grep -q '\[-o OUT \[-f png|tif|pgm|ppm\]' && ok "usage shows -o optional and --format" \
  || bad "usage line: $("$dec" --help | head -2)"
expect "table2 without its images" 1 "erd-bench: $tmp/noimages: No such file or directory" \
  "$bench" table2 --images "$tmp/noimages"

# ------------------------------------------------------- several inputs
awk 'BEGIN{print "P2";print "40 30";print 255;for(y=0;y<30;y++)for(x=0;x<40;x++)print (x+y<35)?30:220}' >"$tmp/a.pgm"
cp "$tmp/a.pgm" "$tmp/b.pgm"
mkdir -p "$tmp/od"
expect "encode several, one missing" 1 "erd-encode: $tmp/missing.pgm: " "$enc" "$tmp/a.pgm" "$tmp/missing.pgm" "$tmp/b.pgm" -O "$tmp/od" -n 40
[ -s "$tmp/od/a.erd" ] && [ -s "$tmp/od/b.erd" ] && ok "the others were encoded" || bad "outputs: $(ls "$tmp/od")"
printf 'junk' >"$tmp/od/j.erd"
mkdir "$tmp/od2"
expect "decode several, one junk" 1 "erd-decode: $tmp/od/j.erd: " "$dec" "$tmp/od/a.erd" "$tmp/od/j.erd" "$tmp/od/b.erd" -O "$tmp/od2"
[ -s "$tmp/od2/a.png" ] && [ -s "$tmp/od2/b.png" ] && [ ! -e "$tmp/od2/j.png" ] && ok "the others were decoded" || bad "outputs: $(ls "$tmp/od2")"
expect "decode several to TIFF" 0 "" "$dec" "$tmp/od/a.erd" "$tmp/od/b.erd" -O "$tmp/od2" -f tif
[ -s "$tmp/od2/a.tif" ] && [ -s "$tmp/od2/b.tif" ] && ok "-O with --format" || bad "tif outputs: $(ls "$tmp/od2")"
expect "encode -O to a missing folder" 1 "erd-encode: $tmp/nodir: No such file or directory" "$enc" "$tmp/a.pgm" -O "$tmp/nodir"
expect "decode -O to a file" 1 "erd-decode: $tmp/a.pgm: Not a directory" "$dec" "$tmp/cam.erd" -O "$tmp/a.pgm"
expect "-o with several inputs" 2 "erd-encode: " "$enc" "$tmp/a.pgm" "$tmp/b.pgm" -o "$tmp/x.erd"

# ------------------------------------------------------------ rate control
for T in 2000 3000 5000; do
  "$enc" "$sample" -o "$tmp/r.erd" --size $T -v 2>"$tmp/err"
  b=$(wc -c <"$tmp/r.erd")
  [ "$b" -le $T ] && [ "$((b * 100))" -ge "$((T * 97))" ] && grep -q '^trials ' "$tmp/err" \
    && ok "--size $T: $b bytes" || bad "--size $T: $b bytes: $(cat "$tmp/err")"
done
"$enc" "$sample" -o "$tmp/r.erd" --size=4KiB && [ "$(wc -c <"$tmp/r.erd")" -le 4096 ] \
  && [ "$(wc -c <"$tmp/r.erd")" -ge 3973 ] && ok "--size=4KiB" || bad "--size=4KiB: $(wc -c <"$tmp/r.erd")"
"$enc" "$sample" -o "$tmp/q.erd" --psnr 27 && "$dec" "$tmp/q.erd" -o "$tmp/q.png" \
  && p=$("$cmp" "$sample" "$tmp/q.png" | sed -n 's/^psnr \([0-9.]*\) dB$/\1/p') \
  && awk "BEGIN{exit !($p >= 27)}" && ok "--psnr 27: $p dB, $(wc -c <"$tmp/q.erd") bytes" || bad "--psnr 27: '$p'"
expect "--size and -n" 2 "erd-encode: -n: " "$enc" "$sample" -o "$tmp/x.erd" --size 3000 -n 500
expect "--size and --psnr" 2 "erd-encode: --size: " "$enc" "$sample" -o "$tmp/x.erd" --size 3000 --psnr 30
expect "--size below any file" 1 "erd-encode: $sample: " "$enc" "$sample" -o "$tmp/x.erd" --size 20
expect "--size malformed" 2 "erd-encode: --size 3x: " "$enc" "$sample" -o "$tmp/x.erd" --size 3x

# ------------------------------------------------------- any resolution
"$dec" "$tmp/cam.erd" -o "$tmp/s1.pgm"
expect "--scale 1 is the decode" 0 "" "$dec" "$tmp/cam.erd" -o "$tmp/s1b.pgm" --scale 1
cmp -s "$tmp/s1.pgm" "$tmp/s1b.pgm" && ok "--scale 1: the same bytes" || bad "--scale 1 differs"
expect "--scale 4" 0 "" "$dec" "$tmp/cam.erd" -o "$tmp/s4.pgm" --scale 4
head -c 20 "$tmp/s4.pgm" | grep -q '2048 2048' && ok "--scale 4: 2048 x 2048" || bad "--scale 4 size: $(head -c 20 "$tmp/s4.pgm")"
expect "--width alone" 0 "" "$dec" "$tmp/cam.erd" -o "$tmp/w.pgm" --width 300
head -c 20 "$tmp/w.pgm" | grep -q '300 300' && ok "--width keeps the aspect" || bad "--width: $(head -c 20 "$tmp/w.pgm")"
expect "--width and --height" 0 "" "$dec" "$tmp/cam.erd" -o "$tmp/wh.pgm" --width 64 --height=16
head -c 20 "$tmp/wh.pgm" | grep -q '64 16' && ok "--width --height" || bad "--width --height: $(head -c 20 "$tmp/wh.pgm")"
expect "--scale=0.25 -O" 0 "" "$dec" "$tmp/cam.erd" -O "$tmp/od" --scale=0.25 -f pgm
head -c 20 "$tmp/od/cam.pgm" | grep -q '128 128' && ok "-O --scale" || bad "-O --scale: $(head -c 20 "$tmp/od/cam.pgm")"
expect "--scale with --width" 2 "erd-decode: --scale: " "$dec" "$tmp/cam.erd" -o "$tmp/x.png" --scale 2 --width 9
expect "--scale without -o" 2 "erd-decode: --scale: " "$dec" "$tmp/cam.erd" --mesh-svg "$tmp/x.svg" --scale 2
expect "--scale too large" 2 "erd-decode: --scale 200: " "$dec" "$tmp/cam.erd" -o "$tmp/x.png" --scale 200
expect "--scale 0" 2 "erd-decode: --scale 0: " "$dec" "$tmp/cam.erd" -o "$tmp/x.png" --scale 0

# ------------------------------------------------------------ option forms
"$enc" "$tmp/a.pgm" -o "$tmp/f1.erd" -d 5
for form in "-d5" "--density=5" "--density 5" "--dens=5" "-vd5"; do
  # shellcheck disable=SC2086
  "$enc" "$tmp/a.pgm" -o "$tmp/f2.erd" $form 2>/dev/null && cmp -s "$tmp/f1.erd" "$tmp/f2.erd" \
    && ok "option form $form" || bad "option form $form"
done
"$enc" "$tmp/a.pgm" -o"$tmp/f3.erd" -d 5 && cmp -s "$tmp/f1.erd" "$tmp/f3.erd" && ok "option form -oFILE" || bad "-oFILE"
"$enc" "$tmp/a.pgm" --output="$tmp/f4.erd" -d 5 && cmp -s "$tmp/f1.erd" "$tmp/f4.erd" && ok "option form --output=FILE" || bad "--output=FILE"
expect "ambiguous prefix" 2 "erd-encode: --s: ambiguous" "$enc" "$tmp/a.pgm" -o "$tmp/x.erd" --s 3
expect "flag with a value" 2 "erd-encode: --grey: takes no value" "$enc" "$tmp/a.pgm" -o "$tmp/x.erd" --grey=1
expect "missing value" 2 "erd-encode: -d: needs PERCENT" "$enc" "$tmp/a.pgm" -o "$tmp/x.erd" -d
cp "$tmp/a.pgm" "$tmp/-dash.pgm"
(cd "$tmp" && "$enc" -o dash.erd -n 40 -- -dash.pgm) && ok "-- ends the options" || bad "--"
for t in "$enc" "$dec" "$info" "$cmp"; do
  name=$(basename "$t")
  "$t" --man >"$tmp/man" && head -1 "$tmp/man" | grep -q "^\.TH $(echo "$name" | tr a-z A-Z) 1" \
    && grep -q '^\.SH OPTIONS' "$tmp/man" && grep -q '^\.SH "EXIT STATUS"' "$tmp/man" \
    && ok "$name --man" || bad "$name --man: $(head -3 "$tmp/man")"
  "$t" --help | awk 'length > 80 {bad = 1} END {exit bad}' && ok "$name --help fits 80 columns" \
    || bad "$name --help has long lines"
done

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
