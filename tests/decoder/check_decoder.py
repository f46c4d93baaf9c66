#!/usr/bin/env python3
"""The decoder stands alone.

usage: check_decoder.py NINJA BUILD_DIR SOURCE_ROOT NM DECODER_SO FULL_SO DECODER_SOURCE...

1. No object of liberd-decoder includes an encoder-side header: the
   compiler's own dependency lists (ninja -t deps) of the object of every
   decoder source (liberd-decoder is linked from liberd's objects of those
   sources) name no header under lib/analysis, lib/fit, lib/generate or
   lib/encode, and no image reader.
2. The decoder library exports a subset of the full library's symbols and
   none of the encoder's (erd_generate*, erd_encode*, erd_mesh_fit*,
   erd_image_read*, erd_payload_encode, erd_fit_*).
3. Prints both libraries' sizes in bytes.
"""
import os
import re
import subprocess
import sys

ENCODER_DIRS = ("lib/analysis/", "lib/fit/", "lib/generate/", "lib/encode/")
ENCODER_FILES = ("lib/image/read.c", "lib/image/png_read.c", "lib/image/tiff_read.c",
                 "lib/image/pnm_read.c", "lib/image/image_metrics.c")
ENCODER_SYMBOLS = re.compile(r"^erd_(generate|encode|mesh_fit|image_read|payload_encode|"
                             r"fit_|image_compare|image_error_map|image_metrics|"
                             r"image_detect_format)")


def exported(nm, lib):
    out = subprocess.run([nm, "-D", "--defined-only", lib], check=True,
                         capture_output=True, text=True).stdout
    syms = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "TtDdBbRr":
            syms.add(parts[2].split("@")[0])
    return {s for s in syms if s.startswith("erd_")}


def main():
    ninja, build, root, nm, dec_so, full_so = sys.argv[1:7]
    root = os.path.realpath(root)
    failures = []
    # the object of source lib/x/y.c is <full library>.p/lib_x_y.c.o
    full_dir = os.path.basename(os.path.realpath(full_so)) + ".p/"
    wanted = {full_dir + os.path.relpath(os.path.realpath(src), root).replace(os.sep, "_") + ".o"
              for src in sys.argv[7:]}
    if not wanted:
        failures.append("no decoder source given")

    deps = subprocess.run([ninja, "-C", build, "-t", "deps"], check=True,
                          capture_output=True, text=True).stdout
    # Blocks: "<object>: #deps N, deps mtime ..." then indented header paths.
    dec_target = os.path.basename(os.path.realpath(dec_so))
    objects = 0
    current = None
    for line in deps.splitlines():
        if line and not line.startswith(" "):
            obj = line.split(":")[0]
            current = obj if obj in wanted else None
            if current is not None:
                objects += 1
                wanted.discard(obj)
            continue
        if current is None or not line.strip():
            continue
        dep = os.path.realpath(os.path.join(build, line.strip()))
        rel = os.path.relpath(dep, root)
        if rel.startswith(ENCODER_DIRS) or rel in ENCODER_FILES:
            failures.append(f"{current} includes the encoder-side {rel}")
    if objects == 0 or wanted:
        failures.append(f"ninja -t deps lists no dependencies for {len(wanted)} object(s) of "
                        f"{dec_target}, e.g. {sorted(wanted)[:1]} (build it first)")

    dec = exported(nm, dec_so)
    full = exported(nm, full_so)
    extra = sorted(dec - full)
    if extra:
        failures.append("exported by the decoder but not the full library: " + ", ".join(extra))
    enc = sorted(s for s in dec if ENCODER_SYMBOLS.match(s))
    if enc:
        failures.append("the decoder exports encoder functions: " + ", ".join(enc))

    dsize, fsize = os.path.getsize(dec_so), os.path.getsize(full_so)
    print(f"{objects} decoder objects checked: no encoder-side header in their includes")
    print(f"exports: decoder {len(dec)}, full {len(full)}")
    print(f"size: {os.path.basename(dec_so)} {dsize} bytes, {os.path.basename(full_so)} "
          f"{fsize} bytes ({100.0 * dsize / fsize:.0f} %)")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
