#!/usr/bin/python3
"""Puts images side by side in one PNG for the docs: .pfm files tone-mapped (2^exposure,
clamped, sRGB), .png files as they are (e.g. `photonmap compare --error-image`), scaled to the
first image's height by pixel repetition, separated by white gaps.

usage: side_by_side.py OUT.png [--exposure E] [--scale N] IMAGE...
Needs Debian's python3 with numpy and matplotlib (/usr/bin/python3)."""
import sys

import matplotlib.image
import numpy as np


def read_pfm(path):
    with open(path, "rb") as f:
        kind = f.readline().strip()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.fromfile(f, dtype="<f4" if scale < 0 else ">f4")
    channels = 3 if kind == b"PF" else 1
    img = data.reshape(h, w, channels)[::-1]
    return np.repeat(img, 3, axis=2) if channels == 1 else img


def to_srgb(linear, exposure):
    v = np.clip(linear * 2.0**exposure, 0, 1)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)


def main(argv):
    out, exposure, scale, paths = argv[0], 0.0, 1, []
    args = iter(argv[1:])
    for a in args:
        if a == "--exposure":
            exposure = float(next(args))
        elif a == "--scale":
            scale = int(next(args))
        else:
            paths.append(a)
    images = []
    for p in paths:
        img = to_srgb(read_pfm(p), exposure) if p.endswith(".pfm") else matplotlib.image.imread(p)
        images.append(np.asarray(img, dtype=np.float64)[..., :3])
    h = images[0].shape[0]
    row = []
    for img in images:
        k = max(1, h // img.shape[0])
        img = np.repeat(np.repeat(img, k, axis=0), k, axis=1)[:h]
        row += [img, np.ones((h, 4, 3))]
    picture = np.concatenate(row[:-1], axis=1)
    picture = np.repeat(np.repeat(picture, scale, axis=0), scale, axis=1)
    matplotlib.image.imsave(out, np.clip(picture, 0, 1))


if __name__ == "__main__":
    main(sys.argv[1:])
