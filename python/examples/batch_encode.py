#!/usr/bin/env python3
"""Encode every image of a folder as .erd files, in parallel, with a progress bar.

    python batch_encode.py IMAGES OUT [--density 0.02] [--grey] [--workers N] [--processes]

Each image (PNG, TIFF, PGM, PPM or PAM, read with liberd's true-depth rules;
colour and alpha kept as they are, or with --grey converted to their BT.709
luma) becomes OUT/<name>.erd, the bytes erd-encode (with the same --grey)
would write. erd releases the GIL while it works, so a thread pool uses every core
(the default, --workers = the number of CPUs); --processes uses a process
pool instead (meshes and bytes pickle, so the same code runs on Dask or Ray
workers). The progress bar is tqdm's when tqdm is installed, else a counter.
"""
import argparse
import concurrent.futures
import os
import pathlib
import sys
import time

import erd

SUFFIXES = {".png", ".tif", ".tiff", ".pgm", ".ppm", ".pam"}


def encode_one(src: pathlib.Path, dst: pathlib.Path, density: float, grey: bool):
    """Encode one image; returns (name, pixels, bytes, PSNR in dB)."""
    image, bits = erd.read_image(src, grey=grey)
    mesh = erd.generate(image, bits, density=density, codec=True)
    data = mesh.to_bytes()
    dst.write_bytes(data)
    return src.name, mesh.width * mesh.height, len(data), mesh.psnr(image)


class Counter:
    """The fallback progress display: 'encoded 3/8' on one line of stderr."""

    def __init__(self, total):
        self.total, self.n = total, 0
        self.update(0)

    def update(self, k=1):
        self.n += k
        print(f"\rencoded {self.n}/{self.total}", end="", file=sys.stderr, flush=True)

    def close(self):
        print(file=sys.stderr)


def progress(total):
    try:
        from tqdm import tqdm
    except ImportError:
        return Counter(total)
    return tqdm(total=total, unit="image")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("images", type=pathlib.Path)
    ap.add_argument("out", type=pathlib.Path)
    ap.add_argument("--density", type=float, default=0.02,
                    help="fraction of the pixels that become vertices (default 0.02)")
    ap.add_argument("--grey", action="store_true",
                    help="encode the BT.709 luma of colour images (as erd-encode --grey)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--processes", action="store_true", help="a process pool, not threads")
    args = ap.parse_args(argv)

    sources = sorted(p for p in args.images.iterdir() if p.suffix.lower() in SUFFIXES)
    if not sources:
        ap.error(f"no PNG, TIFF, PGM, PPM or PAM images in {args.images}")
    args.out.mkdir(parents=True, exist_ok=True)
    pool_type = (concurrent.futures.ProcessPoolExecutor if args.processes
                 else concurrent.futures.ThreadPoolExecutor)
    t0 = time.perf_counter()
    results, failures = [], []
    bar = progress(len(sources))
    with pool_type(args.workers) as pool:
        futures = {pool.submit(encode_one, p, args.out / (p.stem + ".erd"), args.density,
                               args.grey): p
                   for p in sources}
        for fut in concurrent.futures.as_completed(futures):
            try:
                results.append(fut.result())
            except erd.Error as e:  # an unreadable image: report it, go on
                failures.append((futures[fut].name, e))
            bar.update(1)
    bar.close()
    elapsed = time.perf_counter() - t0

    for name, pixels, size, psnr in sorted(results):
        print(f"{name}\t{size} bytes\t{8 * size / pixels:.4f} bpp\t{psnr:.2f} dB")
    for name, e in failures:
        print(f"{name}\tfailed: {e}", file=sys.stderr)
    print(f"{len(results)} images in {elapsed:.2f} s with {args.workers} "
          f"{'processes' if args.processes else 'threads'}", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
