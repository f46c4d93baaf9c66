#!/usr/bin/env python3
"""Throughput of erd.encode on a thread pool of 2 against one thread.

    python bench/threads.py [IMAGES_DIR] [--rounds 10] [--workers 2]

Encodes the same 8 images (read beforehand) with ThreadPoolExecutor(1) and
ThreadPoolExecutor(N), alternately, `rounds` times, and prints the best wall
time of each and the throughput ratio, with each round's own ratio. The
minimum over many rounds approximates each time on an idle machine; the
2-thread runs' CPU/wall says how many cores the machine actually gave
(about 2 when the GIL is released and no other work competes).
"""
import argparse
import concurrent.futures
import pathlib
import statistics
import sys
import time

import erd

ROOT = pathlib.Path(__file__).resolve().parents[2]
NAMES = ["barbara", "boat", "camera", "cthead12", "lena", "mandrill", "peppers", "wheel256"]


def run(pool_size, images):
    """(wall time, CPU time of this process, results)"""
    c0, t0 = time.process_time(), time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(pool_size) as pool:
        out = list(pool.map(lambda ib: erd.encode(ib[0], ib[1], density=0.02), images))
    return time.perf_counter() - t0, time.process_time() - c0, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("images", nargs="?", default=str(ROOT.parent / "shared/images"))
    ap.add_argument("--rounds", type=int, default=10)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    d = pathlib.Path(args.images)
    images = [erd.read_image(d / f"{n}.png") for n in NAMES]
    pixels = sum(a.size for a, _ in images)
    one, many, cpu = [], [], []
    ref = None
    for _ in range(args.rounds):
        t, c, out = run(1, images)
        one.append(t)
        ref = ref or out
        t, c, out = run(args.workers, images)
        many.append(t)
        cpu.append(c / t)
        assert out == ref, "threaded results differ"
    print(f"{len(images)} images, {pixels / 1e6:.2f} Mpixel, rounds {args.rounds}")
    print(f"1 thread : best {min(one):.3f} s  ({[round(t, 3) for t in one]})")
    print(f"{args.workers} threads: best {min(many):.3f} s  ({[round(t, 3) for t in many]}), "
          f"CPU/wall {[round(c, 2) for c in cpu]}")
    print(f"throughput ratio: {min(one) / min(many):.2f}")
    # The ratio of each round's pair, measured back to back:
    ratios = [a / b for a, b in zip(one, many)]
    print(f"per-round ratios: {[round(r, 2) for r in ratios]}, median {statistics.median(ratios):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
