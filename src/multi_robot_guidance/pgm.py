"""The PGM images of map_server maps: the one reader of the map tools and tests (read_pgm) and
the writer of drawn maps (pgm_bytes). Needs numpy.

(human_model has a reader of its own, on purpose: it re-implements the map loading
independently, to check the C++ loader.)
"""
import numpy as np


def read_pgm(path):
    """8-bit P5 / P2 PGM -> uint8 array (row 0 = top), header comments allowed."""
    with open(path, "rb") as handle:
        data = handle.read()
    if data[:2] not in (b"P5", b"P2"):
        raise ValueError(f"{path}: not a P5/P2 PGM")
    tokens, pos = [], 2
    while len(tokens) < 3:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while pos < len(data) and data[pos:pos + 1] not in (b"\n", b"\r"):
                pos += 1
            continue
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace():
            pos += 1
        tokens.append(int(data[start:pos]))
    width, height, maxval = tokens
    if maxval > 255:
        raise ValueError(f"{path}: only 8-bit PGM images are supported")
    if data[:2] == b"P5":
        pixels = np.frombuffer(data[pos + 1:pos + 1 + width * height], dtype=np.uint8)
    else:
        pixels = np.array(data[pos:].split()[:width * height], dtype=np.int64)
    if pixels.size != width * height:
        raise ValueError(f"{path}: truncated image data")
    pixels = pixels.reshape(height, width).astype(np.float64) * (255.0 / maxval)
    return np.round(pixels).astype(np.uint8)


def pgm_bytes(pixels_bottom_up):
    """P5 PGM of a bottom-up pixel array (image row 0 is the top of the map)."""
    height, width = pixels_bottom_up.shape
    header = f"P5\n{width} {height}\n255\n".encode("ascii")
    return header + np.ascontiguousarray(pixels_bottom_up[::-1]).tobytes()
