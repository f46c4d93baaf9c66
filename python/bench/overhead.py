#!/usr/bin/env python3
"""Python call overhead of erd.encode against the C tool's library time.

    python bench/overhead.py [IMAGE] [--tool build/tools/erd-encode] [--runs 20]

erd-encode -v reports the CPU time of its library calls (erd_generate and
erd_encode, image reading excluded); this script times erd.encode(image,
bits, density=0.02, codec=True) -- argument checks, the sample copy, the
same two library calls, the bytes -- in CPU time, alternating the two so
both see the same machine, and prints the best and median of each and
their ratio. Both must be built alike for the ratio to measure the call
overhead rather than compiler flags (the wheel is -O3 by default, the tools'
debugoptimized build -O2: build the package with
`pip install --config-settings=setup-args=-Dbuildtype=debugoptimized
./python` to compare).
"""
import argparse
import pathlib
import re
import statistics
import subprocess
import sys
import tempfile
import time

import erd

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("image", nargs="?", default=str(ROOT.parent / "shared/images/lena.png"))
    ap.add_argument("--tool", default=str(ROOT / "build/tools/erd-encode"))
    ap.add_argument("--runs", type=int, default=20)
    args = ap.parse_args()

    img, bits = erd.read_image(args.image)
    tool_t, py_t = [], []
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "tool.erd"
        for i in range(args.runs + 1):
            p = subprocess.run([args.tool, args.image, "-o", str(out), "-d", "2", "-v"],
                               check=True, capture_output=True, text=True)
            t0 = time.process_time()
            data = erd.encode(img, bits, density=0.02, codec=True)
            t1 = time.process_time()
            if i == 0:  # warm-up; check the bytes once
                assert data == out.read_bytes(), "erd.encode differs from erd-encode"
                continue
            tool_t.append(float(re.search(r"^time ([0-9.]+) s", p.stderr, re.M).group(1)))
            py_t.append(t1 - t0)
    bt, bp = min(tool_t), min(py_t)
    mt, mp = statistics.median(tool_t), statistics.median(py_t)
    print(f"image {args.image}: {img.shape[1]}x{img.shape[0]}, {bits} bits, {len(data)} bytes")
    print(f"erd-encode library time: best {bt * 1e3:.1f} ms, median {mt * 1e3:.1f} ms")
    print(f"erd.encode             : best {bp * 1e3:.1f} ms, median {mp * 1e3:.1f} ms")
    print(f"ratio python/tool      : best {bp / bt:.3f}, median {mp / mt:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
