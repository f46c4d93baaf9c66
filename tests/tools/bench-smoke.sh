#!/bin/sh
# Smoke test of erd-bench: each cheap subcommand runs on committed inputs and
# prints the TSV it documents (header row, expected rows, sane figures). The
# figures themselves are benchmarks, not test targets.
# usage: bench-smoke.sh ERD_BENCH SOURCE_ROOT
set -u
bench=$1 root=$2
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fails=0 passes=0
ok() { passes=$((passes + 1)); echo "ok: $1"; }
bad() { fails=$((fails + 1)); echo "FAIL: $1"; }

# table2 in tuning mode on the committed sample: 4 densities, one method.
if "$bench" table2 --images "$root/tests/data" --tune-image camera --method joint >"$tmp/t2" 2>"$tmp/err"; then
  head -1 "$tmp/t2" | grep -q '^image	density_pct	n	method	psnr	paper_psnr	delta_db	seconds' \
    && ok "table2 header" || bad "table2 header: $(head -1 "$tmp/t2")"
  rows=$(awk -F'\t' 'NR > 1 && $1 == "camera" && $4 == "joint" && $5 > 24 && $5 < 40' "$tmp/t2" | wc -l)
  [ "$rows" -eq 4 ] && ok "table2 rows" || bad "table2: $rows good rows of 4: $(cat "$tmp/t2")"
else bad "table2 (exit $?)"; cat "$tmp/err"; fi

# table2 --summary: the targets go to stderr, the TSV stays clean; the
# tuning image has no paper figures, which the summary says.
if "$bench" table2 --images "$root/tests/data" --tune-image camera --method ed --summary \
  >"$tmp/t2s" 2>"$tmp/err"; then
  grep -q '^# summary: no case with a paper figure ran$' "$tmp/err" \
    && ok "table2 --summary" || bad "table2 --summary: $(cat "$tmp/err")"
  grep -q '^#' "$tmp/t2s" && bad "table2 --summary wrote to the TSV" || ok "table2 --summary TSV"
else bad "table2 --summary (exit $?)"; cat "$tmp/err"; fi

# rd without the external codecs: one liberd point.
if "$bench" rd --images "$root/tests/data" --image camera --densities 1 --steps 0 --no-baselines >"$tmp/rd" 2>"$tmp/err"; then
  awk -F'\t' 'NR == 2 && NF == 8 && $1 == "camera" && $2 == "erd" && $4 > 1000 && $6 > 24 && $8 == $6 {f = 1} END {exit !f}' "$tmp/rd" \
    && ok "rd row" || bad "rd: $(cat "$tmp/rd")"
else bad "rd (exit $?)"; cat "$tmp/err"; fi

# rd --color on a synthetic 48 x 40 RGB image (gradients and a disc) in
# color/, as the shared images folder has it. The PSNR may be NA while the
# stream holds fewer channels than the colour mesh; the row must be there.
if command -v python3 >/dev/null 2>&1; then
  mkdir -p "$tmp/img/color"
  python3 - "$tmp/img/color/tiny.png" <<'EOF'
import struct, sys, zlib
w, h = 48, 40
rows = b''.join(b'\0' + bytes(v for x in range(w) for v in
                (x * 5, y * 6, 200 if (x - 24) ** 2 + (y - 20) ** 2 < 120 else 40))
                for y in range(h))
def chunk(kind, body):
    return struct.pack('>I', len(body)) + kind + body + struct.pack('>I', zlib.crc32(kind + body))
open(sys.argv[1], 'wb').write(b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0))
                              + chunk(b'IDAT', zlib.compress(rows)) + chunk(b'IEND', b''))
EOF
  if "$bench" rd --color --images "$tmp/img" --densities 4 --steps 0 --no-baselines >"$tmp/rdc" 2>"$tmp/err"; then
    head -1 "$tmp/rdc" | grep -q '	decode_ms	luma_psnr$' && ok "rd --color header" \
      || bad "rd --color header: $(head -1 "$tmp/rdc")"
    awk -F'\t' 'NR == 2 && NF == 8 && $1 == "tiny" && $2 == "erd" && $4 > 0 && ($6 == "NA" || $6 > 20) {f = 1} END {exit !f}' "$tmp/rdc" \
      && ok "rd --color row" || bad "rd --color: $(cat "$tmp/rdc")"
  else bad "rd --color (exit $?)"; cat "$tmp/err"; fi
else echo "skip: rd --color (no python3 to write the image)"; fi

# decode timing of a golden vector.
if "$bench" decode -r 2 "$root/formats/vectors/v4-64x48-12bit.erd" >"$tmp/dec" 2>"$tmp/err"; then
  awk -F'\t' 'NR == 2 && $2 == 64 && $3 == 48 && $8 == 2 {f = 1} END {exit !f}' "$tmp/dec" \
    && ok "decode row" || bad "decode: $(cat "$tmp/dec")"
else bad "decode (exit $?)"; cat "$tmp/err"; fi

# scale: the mesh at 3x and a bicubic upscale, with the comparison picture.
if "$bench" scale -s 3 -r 1 --picture "$tmp/cmp.png" --crop 8,8,16,16 "$root/formats/vectors/v4-64x48-12bit.erd" >"$tmp/sc" 2>"$tmp/err"; then
  awk -F'\t' 'NR == 2 && $2 == 64 && $5 == 192 && $6 == 144 {f = 1} END {exit !f}' "$tmp/sc" \
    && [ -s "$tmp/cmp.png" ] && ok "scale row and picture" || bad "scale: $(cat "$tmp/sc")"
else bad "scale (exit $?)"; cat "$tmp/err"; fi

# usage errors exit 2.
"$bench" no-such-subcommand >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] && ok "unknown subcommand: exit 2" || bad "unknown subcommand: exit $rc"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
