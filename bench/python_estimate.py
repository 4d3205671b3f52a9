"""Speed of the Python module (issue 17, item 6): estimate() over a million points against the
C++ radiance-estimate loop on the same photons and points, and render() against the command
line. Medians of `repeats` runs; docs/performance.md has the figures.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_estimate.py [build/photonmap]
"""
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import photonmap

cli = sys.argv[1] if len(sys.argv) > 1 else "build/photonmap"
repeats = 3


def median_seconds(f):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


scene = photonmap.load()
maps = photonmap.trace_photons(scene, photons=1_000_000, caustic_photons=0, seed=1)
g = maps.global_map
rng = np.random.default_rng(1)
pick = rng.integers(0, len(g), 1_000_000)
points = np.ascontiguousarray(g.positions[pick])
normals = np.ascontiguousarray(g.normals[pick])
for k in (50, 100):
    s = median_seconds(lambda: g.estimate(points, normals, k=k, max_radius=0.1))
    print(f"estimate, {len(g)} photons, 1M points at photons, k={k}: "
          f"{len(points) / s / 1e6:.3f} M points/s")

# The photon mapper, as in the figures of docs/performance.md.
options = ["--integrator", "photonmap", "--width", "256", "--height", "256", "--seed", "1", "-q"]
with tempfile.TemporaryDirectory() as d:
    cli_s = median_seconds(lambda: subprocess.run([cli, "render", "-o", d + "/x.pfm", *options],
                                                   check=True))
py_s = median_seconds(lambda: photonmap.render(scene, integrator="photonmap", width=256,
                                                  height=256, seed=1))
print(f"render of the default scene at 256x256: CLI {cli_s:.2f} s (process included), "
      f"render() {py_s:.2f} s, ratio {py_s / cli_s:.3f}")
