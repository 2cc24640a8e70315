"""Write a PNG preview of a map_server map (YAML + 8-bit PGM), e.g. for the docs.

Usage:
    map_preview.py MAP.yaml OUTPUT.png [--max-size PIXELS] [--scale-bar]
                   [--crop X0 Y0 X1 Y1] [--zoom N]

The image is the map as drawn (free white, walls black, unknown grey), shrunk by a whole
factor (taking the darkest pixel of each block, so thin walls stay visible) until neither side
exceeds --max-size (default 600). --scale-bar adds a white strip under the map with a 5 m long bar.
--crop keeps only the world rectangle [X0, X1] x [Y0, Y1] (metres, the map's frame), and
--zoom N (instead of shrinking) repeats every pixel N times, for close-ups of a detail.
The PNG is written to a temporary file and renamed into place. Needs Python 3 and numpy;
the PNG encoder is the standard library's zlib.
"""
import argparse
import os
import struct
import sys
import zlib

import numpy as np
import yaml

from multi_robot_guidance.files import write_atomically
from multi_robot_guidance.pgm import read_pgm


def png_bytes(grey):
    """Greyscale 8-bit PNG of a uint8 array."""
    height, width = grey.shape
    raw = b"".join(b"\x00" + grey[row].tobytes() for row in range(height))

    def chunk(kind, payload):
        body = kind + payload
        return struct.pack(">I", len(payload)) + body + struct.pack(">I", zlib.crc32(body))

    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def shrink(grey, factor):
    """Darkest pixel of each factor x factor block (edges padded with white)."""
    if factor <= 1:
        return grey
    height, width = grey.shape
    ph, pw = -height % factor, -width % factor
    padded = np.pad(grey, ((0, ph), (0, pw)), constant_values=255)
    return padded.reshape(padded.shape[0] // factor, factor,
                          padded.shape[1] // factor, factor).min(axis=(1, 3))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("map_yaml")
    parser.add_argument("output_png")
    parser.add_argument("--max-size", type=int, default=600)
    parser.add_argument("--scale-bar", action="store_true")
    parser.add_argument("--crop", type=float, nargs=4, metavar=("X0", "Y0", "X1", "Y1"))
    parser.add_argument("--zoom", type=int, default=0)
    args = parser.parse_args(argv[1:])
    try:
        with open(args.map_yaml, "r", encoding="utf-8") as handle:
            meta = yaml.safe_load(handle)
        image = meta["image"]
        if not os.path.isabs(image):
            image = os.path.join(os.path.dirname(args.map_yaml), image)
        grey = read_pgm(image)
        resolution = float(meta["resolution"])
        origin = [float(v) for v in meta["origin"]]
    except (OSError, ValueError, KeyError, TypeError, yaml.YAMLError) as err:
        print(f"{args.map_yaml}: cannot read map: {err}", file=sys.stderr)
        return 1
    if args.crop:
        x0, y0, x1, y1 = args.crop
        height = grey.shape[0]
        c0 = max(0, int((min(x0, x1) - origin[0]) / resolution))
        c1 = min(grey.shape[1], int((max(x0, x1) - origin[0]) / resolution))
        # Image row 0 is the top of the map (largest y).
        r0 = max(0, height - int((max(y0, y1) - origin[1]) / resolution))
        r1 = min(height, height - int((min(y0, y1) - origin[1]) / resolution))
        if c0 >= c1 or r0 >= r1:
            print(f"{args.map_yaml}: --crop is outside the map", file=sys.stderr)
            return 1
        grey = grey[r0:r1, c0:c1]
    if args.zoom > 0:
        factor = 1
        small = grey.repeat(args.zoom, 0).repeat(args.zoom, 1)
        resolution /= args.zoom
    else:
        factor = max(1, -(-max(grey.shape) // max(1, args.max_size)))
        small = shrink(grey, factor).copy()
    if args.scale_bar:
        # A white strip under the map holding a 5 m bar.
        bar = int(round(5.0 / (resolution * factor)))
        strip = np.full((12, small.shape[1]), 255, dtype=np.uint8)
        strip[5:8, 4:4 + bar] = 0
        small = np.vstack([small, strip])
    write_atomically(args.output_png, png_bytes(small))
    return 0
