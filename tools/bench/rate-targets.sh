#!/bin/sh
# Issue 15's rate-control targets: lena, peppers and bull at 2, 4, 8 and
# 16 kB. For each, erd-encode --size T, then the single encode that makes
# the very same file (-n N --step S --set ed_grid_block=B --set
# edge_budget=E, as -v reports them), both timed in the same run (CPU time,
# user + system, by /usr/bin/time); time_ratio is the first over the second.
# usage: tools/bench/rate-targets.sh build/tools/erd-encode IMAGES_DIR [ENCODER OPTIONS]
set -u
E=$1 D=$2; shift 2
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
printf "image\ttarget\tbytes\tof_target\tpoints\tstep\tgrid\tpsnr\ttrials\tsize_cpu_s\tsingle_cpu_s\ttime_ratio\tsame_file\n"
for img in lena peppers bull; do
  for T in 2000 4000 8000 16000; do
    /usr/bin/time -f "%U %S" -o $tmp/t1 "$E" "$D/$img.png" -o $tmp/r.erd --size $T -v "$@" 2>$tmp/v1
    b=$(sed -n 's/^bytes //p' $tmp/v1); n=$(sed -n 's/^points //p' $tmp/v1)
    p=$(sed -n 's/^psnr \([0-9.]*\) dB/\1/p' $tmp/v1); tr=$(sed -n 's/^trials //p' $tmp/v1)
    st=$(sed -n 's/^value_step //p' $tmp/v1); g=$(sed -n 's/^ed_grid_block //p' $tmp/v1)
    eb=$(sed -n 's/^edge_budget //p' $tmp/v1)
    /usr/bin/time -f "%U %S" -o $tmp/t2 "$E" "$D/$img.png" -o $tmp/s.erd -n $n --step $st \
      --set ed_grid_block=$g --set edge_budget=$eb 2>/dev/null
    same=$(cmp -s $tmp/r.erd $tmp/s.erd && echo yes || echo no)
    t1=$(awk '{print $1+$2}' $tmp/t1); t2=$(awk '{print $1+$2}' $tmp/t2)
    printf "%s\t%s\t%s\t%.4f\t%s\t%s\t%s\t%s\t%s\t%.2f\t%.2f\t%.2f\t%s\n" $img $T $b $(echo "$b $T" | awk '{print $1/$2}') $n $st $g $p $tr $t1 $t2 $(echo "$t1 $t2" | awk '{print $1/$2}') $same
  done
done
