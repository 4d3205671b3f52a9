# A million-photon map exposed to numpy and freed, 20 times over, leaves the process no larger
# (issue 17, test 5). Heavy: about 20 traces of half a million photons.
import ctypes
import gc
import os

import numpy as np

import photonmap
from conftest import SOURCE_DIR


def resident_bytes():
    # Freed memory that malloc keeps in its arenas is returned first: what stays is live.
    ctypes.CDLL("libc.so.6").malloc_trim(0)
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_maps_and_their_arrays_are_freed():
    scene = photonmap.load(SOURCE_DIR / "scenes" / "furnace.json")
    sizes = []
    for cycle in range(20):
        maps = photonmap.trace_photons(scene, photons=500000, seed=cycle)
        g = maps.global_map
        assert len(g) > 900000  # 1 + ρ + ρ² + … = 2 stores per photon
        arrays = [g.positions, g.powers, g.directions, g.normals,
                  g.estimate(g.positions[:1000], -g.positions[:1000])]
        assert float(np.sum(arrays[1])) > 0
        del g, maps, arrays
        gc.collect()
        sizes.append(resident_bytes())
    # A map left behind each cycle would add 32 MB of photons, an array 12 MB: over the last ten
    # cycles at least 120 MB. The allocator's caches for the worker threads settle first: by
    # the fifth cycle on an idle machine (39, 70, 83, 89, 92, 92, 93, 93, 95, 95, 96 MB), but
    # only by the sixteenth beside another render (39, 49, 79, 53, 106, 110, 59, 88, 98, 100,
    # 101, 102, 105, 105, 115, 116, 117, 117, 118, 118 MB), where growth from the fifth failed
    # the old bound of 16 MB. So growth is measured over the last ten cycles, against 32 MB.
    growth = sizes[-1] - sizes[9]
    assert growth < 32 * 2 ** 20, [s // 2 ** 20 for s in sizes]
