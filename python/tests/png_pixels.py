"""The pixels of the 8-bit RGBA PNGs a4d render writes, with the standard library alone (zlib):
what a test compares a render's arrays with."""

import struct
import zlib

import numpy as np


def read_rgba_png(path):
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    position, compressed, width, height = 8, b"", 0, 0
    while position < len(data):
        length, kind = struct.unpack(">I4s", data[position:position + 8])
        body = data[position + 8:position + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour_type = struct.unpack(">IIBB", body[:10])
            assert (depth, colour_type) == (8, 6), f"{path}: not 8-bit RGBA"
        elif kind == b"IDAT":
            compressed += body
        position += 12 + length
    raw = zlib.decompress(compressed)
    stride = width * 4
    rows = np.zeros((height, stride), dtype=np.int32)
    previous = np.zeros(stride, dtype=np.int32)
    for y in range(height):
        start = y * (stride + 1)
        kind = raw[start]
        line = np.frombuffer(raw[start + 1:start + 1 + stride], dtype=np.uint8).astype(np.int32)
        if kind == 0:
            out = line.copy()
        elif kind == 2:
            out = (line + previous) & 0xFF
        else:  # sub, average, Paeth: each byte depends on the one before it in the row
            out = np.zeros(stride, dtype=np.int32)
            for x in range(stride):
                left = out[x - 4] if x >= 4 else 0
                up = previous[x]
                corner = previous[x - 4] if x >= 4 else 0
                if kind == 1:
                    predictor = left
                elif kind == 3:
                    predictor = (left + up) // 2
                else:
                    p = left + up - corner
                    pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                    predictor = left if pa <= pb and pa <= pc else up if pb <= pc else corner
                out[x] = (line[x] + predictor) & 0xFF
        rows[y] = out
        previous = out
    return rows.reshape(height, width, 4).astype(np.uint8)
