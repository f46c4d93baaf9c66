#!/bin/sh
# Reruns the tuning measurements of docs/tuning.md (never on
# the Table II images): the tuning photos of the benchmark images plus three
# synthetic soft-edge images made by edges-mesh.
#
#   tune.sh BUILD mesh [--set NAME=VALUE]...
#       erd-bench table2 on camera, boat, barbara, man, mandrill, synth1-3 at
#       0.5, 1, 2, 3 %; prints the mean PSNR of photos, synthetic images and
#       all, and per method (erded, paper, joint).
#   [REF_ENCODE=PATH] tune.sh BUILD rd [erd-encode options]...
#       erd-encode at 0.7, 1, 1.5, 2, 3, 4 % on camera, boat, man, barbara,
#       synth1-2, against the same runs with a reference: the erd-encode at
#       PATH with its own defaults when REF_ENCODE is set (another build, e.g.
#       the codec before a change), else a fixed one, the per-vertex
#       defaults as they were when the codec was tuned
#       (step 1, edge_budget 0.85, no grid, refinement weight 0.5 and radius
#       6, no oversampling, Douglas-Peucker tolerance 1.0): the
#       mean PSNR difference at equal file size (BD-PSNR, linear in log bytes
#       over the overlap of the curves).
#   [REF_ENCODE=PATH] tune.sh BUILD colour [--set NAME=VALUE]...
#       erd-encode on the colour images (lena, peppers and mandrill in
#       colour/) at 0.5, 1, 2, 3, 4 %, with these options against the same
#       runs with the codec's defaults (or the erd-encode at PATH with its
#       own): BD-PSNR of the RGB PSNR, as rd.
#
# BUILD is a meson build directory; images come from $ERD_SHARED_IMAGES or
# the folder BUILD was configured with (-Dshared_images). Single-threaded;
# takes 10-60 s.
set -eu

# BD-PSNR of the "new" rows of FILE (variant image bytes psnr) against the
# "ref" rows, per image and in the mean.
bd_psnr() {
  awk '{ n = ++cnt[$1 " " $2]; x[$1 " " $2, n] = log($3); y[$1 " " $2, n] = $4; img[$2] = 1 }
    function at(key, v,   k) { for (k = 1; k < cnt[key]; k++)
        if (x[key, k] <= v && v <= x[key, k + 1])
          return y[key, k] + (y[key, k + 1] - y[key, k]) * (v - x[key, k]) / (x[key, k + 1] - x[key, k]);
      return "" }
    END { tot = 0; ni = 0
      for (i in img) { r = "ref " i; e = "new " i
        lo = x[r, 1] > x[e, 1] ? x[r, 1] : x[e, 1]
        hi = x[r, cnt[r]] < x[e, cnt[e]] ? x[r, cnt[r]] : x[e, cnt[e]]
        s = 0; for (k = 0; k <= 20; k++) { v = lo + (hi - lo) * k / 20; s += at(e, v) - at(r, v) }
        printf "%-10s BD-PSNR %+.3f dB\n", i, s / 21; tot += s / 21; ni++ }
      printf "mean       BD-PSNR %+.3f dB\n", tot / ni }' "$1"
}

build=$1 mode=$2
shift 2
src=$(cd "$(dirname "$0")/../.." && pwd)
images=${ERD_SHARED_IMAGES:-$(cat "$build/shared-images-dir")}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for p in camera boat barbara man mandrill; do ln -s "$images/$p.png" "$tmp/$p.png"; done
for s in 1 2 3; do "$build/tests/edges/edges-mesh" --write-synth $s "$tmp/synth$s.png" >/dev/null; done

case $mode in
mesh)
  "$build/tools/erd-bench" table2 --images "$tmp" --method erded --method paper --method joint \
    --tune-image camera --tune-image boat --tune-image barbara --tune-image man \
    --tune-image mandrill --tune-image synth1 --tune-image synth2 --tune-image synth3 "$@" |
  awk -F'\t' 'NR > 1 { k = ($1 ~ /synth/) ? "s" : "p"; s[k] += $5; n[k]++; t += $5; c++; m[$4] += $5; mc[$4]++ }
    END { printf "photos %.3f synthetic %.3f all %.3f | erded %.3f paper %.3f joint %.3f\n",
          s["p"] / n["p"], s["s"] / n["s"], t / c, m["erded"] / mc["erded"],
          m["paper"] / mc["paper"], m["joint"] / mc["joint"] }'
  ;;
rd)
  new_opts="$*" # options are single words: split them again below
  # the per-vertex defaults, spelled out so the reference never moves with
  # erd_generate_options_init_codec()
  ref_opts="--step 1 --set edge_budget=0.85 --set ed_grid_block=0 --set ed_refine_weight=0.5"
  ref_opts="$ref_opts --set ed_refine_radius=6 --set ed_refine_oversample=0 --set dp_tolerance=1.0"
  ref_opts="$ref_opts --set point_selection=1 --set mmsodd_symmetric=0"
  for img in camera boat man barbara synth1 synth2; do
    for d in 0.7 1 1.5 2 3 4; do
      for variant in ref new; do
        enc="$build/tools/erd-encode"
        if [ $variant = ref ]; then opts=$ref_opts; else opts=$new_opts; fi
        if [ $variant = ref ] && [ -n "${REF_ENCODE:-}" ]; then enc=$REF_ENCODE opts=; fi
        # shellcheck disable=SC2086
        "$enc" "$tmp/$img.png" -o "$tmp/x.erd" -d $d -v $opts 2>&1 |
          awk -v i=$img -v v=$variant '/^bytes/ { b = $2 } /^psnr/ { p = $2 } END { print v, i, b, p }'
      done
    done
  done >"$tmp/rd.txt"
  bd_psnr "$tmp/rd.txt"
  ;;
colour)
  new_opts="$*"
  for img in lena peppers mandrill; do
    for d in 0.5 1 2 3 4; do
      for variant in ref new; do
        enc="$build/tools/erd-encode"
        if [ $variant = ref ]; then opts=; else opts=$new_opts; fi
        if [ $variant = ref ] && [ -n "${REF_ENCODE:-}" ]; then enc=$REF_ENCODE; fi
        # shellcheck disable=SC2086
        "$enc" "$images/color/${img}_color.png" -o "$tmp/x.erd" -d $d -v \
          -j 1 $opts 2>&1 |
          awk -v i=$img -v v=$variant '/^bytes/ { b = $2 } /^psnr/ { p = $2 } END { print v, i, b, p }'
      done
    done
  done >"$tmp/colour.txt"
  bd_psnr "$tmp/colour.txt"
  ;;
*) echo "usage: tune.sh BUILD mesh|rd|colour [options]" >&2; exit 2 ;;
esac
