#!/usr/bin/env python3
"""Print what a grey PNG stores, as a viewer that ignores sBIT sees it:
"depth D sbit S max M" (S is 0 without an sBIT chunk; M the largest raw
sample). With --svg, the PNG is the data URI inside an SVG file. With
--claim, write instead the 69-byte PNG of issue 15 whose header claims
16000 x 16000 at 16 bits over 12 bytes of IDAT.
usage: pngraw.py [--svg | --claim] FILE"""
import base64
import re
import struct
import sys
import zlib


def samples(png):
    assert png[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
    pos, idat, sbit = 8, b'', 0
    while pos < len(png):
        n, kind = struct.unpack('>I4s', png[pos:pos + 8])
        body = png[pos + 8:pos + 8 + n]
        if kind == b'IHDR':
            w, h, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', body)
            assert ctype == 0 and interlace == 0, 'grey, not interlaced'
        elif kind == b'sBIT':
            sbit = body[0]
        elif kind == b'IDAT':
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    bpp = 2 if depth == 16 else 1  # filter unit in bytes
    stride = (w * depth + 7) // 8
    prev = bytearray(stride)
    top = 0
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else b if pb <= pc else c
                line[i] = (line[i] + pr) & 255
        prev = line
        if depth == 16:
            vals = [line[2 * x] << 8 | line[2 * x + 1] for x in range(w)]
        elif depth == 8:
            vals = list(line[:w])
        else:
            per = 8 // depth
            vals = [(line[x // per] >> (8 - depth * (x % per + 1))) & ((1 << depth) - 1)
                    for x in range(w)]
        top = max(top, max(vals))
    return depth, sbit, top


def chunk(kind, body):
    return struct.pack('>I', len(body)) + kind + body + \
        struct.pack('>I', zlib.crc32(kind + body) & 0xffffffff)


def main():
    args = sys.argv[1:]
    if args and args[0] == '--claim':
        ihdr = struct.pack('>IIBBBBB', 16000, 16000, 16, 0, 0, 0, 0)
        png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', ihdr) + \
            chunk(b'IDAT', b'\x78\x9c\xed\xc1\x01\x0d\x00\x00\x00\xc2\xa0\xf7') + chunk(b'IEND', b'')
        open(args[1], 'wb').write(png)
        return
    svg = args and args[0] == '--svg'
    data = open(args[-1], 'rb').read()
    if svg:
        m = re.search(rb'data:image/png;base64,([A-Za-z0-9+/=]+)', data)
        data = base64.b64decode(m.group(1))
    depth, sbit, top = samples(data)
    print('depth %d sbit %d max %d' % (depth, sbit, top))


main()
