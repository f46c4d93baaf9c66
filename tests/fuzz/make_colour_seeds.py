#!/usr/bin/env python3
"""Write the synthetic colour seeds of the image fuzz corpus
(tests/fuzz/corpus/image/colour-*): small PNG (RGB, RGBA 16-bit, palette
with tRNS, grey+alpha), TIFF (RGB tiled, RGBA separate planes), PPM (P6,
P3) and PAM (RGB_ALPHA) files built here byte by byte from formulas, so
that the corpus holds no outside image.
usage: make_colour_seeds.py DIR"""
import os
import struct
import sys
import zlib


def pixels(w, h, spp, top):
    return [[(x * 37 + y * 11 + c * 53) % (top + 1) for c in range(spp)]
            for y in range(h) for x in range(w)]


def png(ctype, depth, w, h, rows, extra=b''):
    def chunk(kind, body):
        return (struct.pack('>I', len(body)) + kind + body +
                struct.pack('>I', zlib.crc32(kind + body) & 0xffffffff))
    raw = b''.join(b'\0' + r for r in rows)
    return (b'\x89PNG\r\n\x1a\n' +
            chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, depth, ctype, 0, 0, 0)) + extra +
            chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b''))


def png_samples(ctype, depth, w, h, spp):
    px = pixels(w, h, spp, (1 << depth) - 1)
    fmt = '>H' if depth == 16 else '>B'
    rows = [b''.join(struct.pack(fmt, v) for p in px[y * w:(y + 1) * w] for v in p)
            for y in range(h)]
    return png(ctype, depth, w, h, rows)


def palette_png(w, h):
    def chunk(kind, body):
        return (struct.pack('>I', len(body)) + kind + body +
                struct.pack('>I', zlib.crc32(kind + body) & 0xffffffff))
    plte = bytes(v for i in range(16) for v in (i * 16, 255 - i * 16, (i * 77) % 256))
    trns = bytes(i * 17 for i in range(8))
    rows = [bytes(((x + y) % 16) << 4 | ((x + y + 1) % 16) for x in range((w + 1) // 2))
            for y in range(h)]
    return png(3, 4, w, h, rows, chunk(b'PLTE', plte) + chunk(b'tRNS', trns))


def tiff(w, h, spp, bps, tile, planar, extra):
    """Little-endian uncompressed TIFF, RGB photometric; tiles of `tile`
    square pixels or one strip; planar 1 (contiguous) or 2 (separate)."""
    top = (1 << bps) - 1
    px = pixels(w, h, spp, top)
    fmt = '<H' if bps == 16 else '<B'
    planes = spp if planar == 2 else 1
    per = 1 if planar == 2 else spp
    blocks = []
    tw, th = (tile, tile) if tile else (w, h)
    for p in range(planes):
        for y0 in range(0, h, th):
            for x0 in range(0, w, tw):
                out = b''
                for y in range(y0, y0 + th):
                    for x in range(x0, x0 + tw):
                        for k in range(per):
                            c = p if planes > 1 else k
                            v = px[y * w + x][c] if x < w and y < h else 0
                            out += struct.pack(fmt, v)
                    if not tile and y + 1 >= h:
                        break
                blocks.append(out)
    data = b''.join(blocks)
    offsets, pos = [], 8
    for b in blocks:
        offsets.append(pos)
        pos += len(b)
    tags = []   # (tag, type, count, value bytes)

    def short(tag, values):
        tags.append((tag, 3, len(values), b''.join(struct.pack('<H', v) for v in values)))

    def long_(tag, values):
        tags.append((tag, 4, len(values), b''.join(struct.pack('<I', v) for v in values)))
    long_(256, [w])
    long_(257, [h])
    short(258, [bps] * spp)
    short(259, [1])
    short(262, [2])
    short(277, [spp])
    short(284, [planar])
    if extra is not None:
        short(338, [extra])
    if tile:
        long_(322, [tile])
        long_(323, [tile])
        long_(324, offsets)
        long_(325, [len(b) for b in blocks])
    else:
        long_(273, offsets)
        long_(278, [h])
        long_(279, [len(b) for b in blocks])
    tags.sort()
    ifd_pos = 8 + len(data)
    ifd_len = 2 + 12 * len(tags) + 4
    tail, entries = b'', b''
    for tag, typ, count, value in tags:
        if len(value) <= 4:
            entries += struct.pack('<HHI', tag, typ, count) + value.ljust(4, b'\0')
        else:
            entries += struct.pack('<HHII', tag, typ, count, ifd_pos + ifd_len + len(tail))
            tail += value
    return (b'II*\0' + struct.pack('<I', ifd_pos) + data + struct.pack('<H', len(tags)) +
            entries + struct.pack('<I', 0) + tail)


def netpbm_p6(w, h, top):
    px = pixels(w, h, 3, top)
    fmt = '>H' if top > 255 else '>B'
    return (b'P6\n%d %d\n%d\n' % (w, h, top) +
            b''.join(struct.pack(fmt, v) for p in px for v in p))


def netpbm_p3(w, h, top):
    px = pixels(w, h, 3, top)
    return (b'P3\n# plain\n%d %d\n%d\n' % (w, h, top) +
            b'\n'.join(b' '.join(b'%d' % v for v in p) for p in px) + b'\n')


def pam(w, h, top):
    px = pixels(w, h, 4, top)
    fmt = '>H' if top > 255 else '>B'
    return (b'P7\nWIDTH %d\nHEIGHT %d\nDEPTH 4\nMAXVAL %d\nTUPLTYPE RGB_ALPHA\nENDHDR\n' %
            (w, h, top) + b''.join(struct.pack(fmt, v) for p in px for v in p))


def main():
    out = sys.argv[1]
    seeds = {
        'colour-rgb8.png': png_samples(2, 8, 7, 5, 3),
        'colour-rgba16.png': png_samples(6, 16, 5, 3, 4),
        'colour-ga8.png': png_samples(4, 8, 6, 4, 2),
        'colour-pal4-trns.png': palette_png(9, 4),
        'colour-rgb8-tiled.tif': tiff(19, 17, 3, 8, 16, 1, None),
        'colour-rgba16-planes.tif': tiff(6, 5, 4, 16, 0, 2, 2),
        'colour-p6.ppm': netpbm_p6(5, 4, 255),
        'colour-p6-10bit.ppm': netpbm_p6(3, 2, 1023),
        'colour-p3.ppm': netpbm_p3(3, 2, 15),
        'colour-rgba.pam': pam(4, 3, 255),
    }
    for name, data in seeds.items():
        with open(os.path.join(out, name), 'wb') as f:
            f.write(data)


if __name__ == '__main__':
    main()
