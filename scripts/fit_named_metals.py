#!/usr/bin/python3
"""The RGB (eta, k) of pbrt-v4's named metals (src/io/pbrt/spectrum.cpp), fitted to pbrt-v4's
own rendering: a smooth sphere of each metal under a uniform white `infinite` light, seen by an
orthographic camera, so that the pixel at distance r from the centre shows F(cos θ = √(1 − r²))
as pbrt's spectral renderer turns it into linear sRGB. Per channel, least squares over the
pixels with cos θ from 1 down to 0.24 (the rim mixes with the background).

usage: scripts/fit_named_metals.py PBRT OUTDIR      (Debian's python3 with numpy and scipy)
"""
import os
import subprocess
import sys

import numpy as np
from scipy.optimize import least_squares

METALS = ["Ag", "Al", "Au", "Cu", "CuZn", "MgO", "TiO2"]
SCENE = """LookAt 0 0 5  0 0 0  0 1 0
Camera "orthographic" "float screenwindow" [-1 1 -1 1]
Sampler "halton" "integer pixelsamples" 64
Integrator "path" "integer maxdepth" 1
PixelFilter "box" "float xradius" 0.5 "float yradius" 0.5
Film "rgb" "integer xresolution" 400 "integer yresolution" 400 "string filename" "{m}.pfm"
WorldBegin
LightSource "infinite" "rgb L" [1 1 1]
Material "conductor" "spectrum eta" "metal-{m}-eta" "spectrum k" "metal-{m}-k"
Shape "sphere" "float radius" 1
"""


def read_pfm(path):
    with open(path, "rb") as f:
        f.readline()
        w, h = map(int, f.readline().split())
        scale = float(f.readline())
        data = np.fromfile(f, "<f4" if scale < 0 else ">f4").reshape(h, w, 3)
    return data[::-1]


def fresnel(c, eta, k):
    n = eta + 1j * k
    cos_t = np.sqrt(1 - (1 - c * c) / (n * n))
    r_par = (n * c - cos_t) / (n * c + cos_t)
    r_perp = (c - n * cos_t) / (c + n * cos_t)
    return 0.5 * (abs(r_par) ** 2 + abs(r_perp) ** 2)


def fit(image):
    h, w, _ = image.shape
    ys, xs = np.mgrid[0:h, 0:w]
    x, y = (xs + 0.5) / w * 2 - 1, (ys + 0.5) / h * 2 - 1
    r2 = x * x + y * y
    inside = r2 < 0.97**2
    c = np.sqrt(1 - r2[inside])
    out = []
    for ch in range(3):
        v = image[inside][:, ch]
        best = None
        for eta0 in (0.5, 1.5, 2.5):
            for k0 in (0.0, 1.0, 4.0):
                s = least_squares(lambda p: fresnel(c, p[0], p[1]) - v, [eta0, k0],
                                  bounds=([1e-3, 0], [10, 20]))
                if best is None or s.cost < best.cost:
                    best = s
        out.append(best.x)
    return out


def main():
    pbrt, outdir = sys.argv[1], sys.argv[2]
    os.makedirs(outdir, exist_ok=True)
    for m in METALS:
        with open(os.path.join(outdir, m + ".pbrt"), "w") as f:
            f.write(SCENE.format(m=m))
        subprocess.run([pbrt, "--quiet", m + ".pbrt"], cwd=outdir, check=True)
        (er, kr), (eg, kg), (eb, kb) = fit(read_pfm(os.path.join(outdir, m + ".pfm")))
        print(f'    {{"{m}", {{{er:.4f}f, {eg:.4f}f, {eb:.4f}f}}, {{{kr:.4f}f, {kg:.4f}f, {kb:.4f}f}}}},')


if __name__ == "__main__":
    main()
