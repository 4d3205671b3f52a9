# trace_photons on the furnace (issue 17, test 2): the photons' power against the light's times
# the albedo series, estimate() against the closed-form irradiance, nearest() against a
# brute-force numpy search; the arrays' layout and the argument errors (test 3).
import math

import numpy as np
import pytest

import photonmap
from conftest import SOURCE_DIR

# scenes/furnace.json: a point light of power Φ at the centre of a closed diffuse sphere of
# radius R = 1 and albedo ρ = 0.5.
PHI, RHO, R = 39.4784176, 0.5, 1.0
EMITTED = 100000


@pytest.fixture(scope="module")
def furnace():
    return photonmap.trace_photons(photonmap.load(SOURCE_DIR / "scenes" / "furnace.json"),
                                   photons=EMITTED, seed=3)


def sphere_points(n):
    """n points spread evenly over the unit sphere (a Fibonacci lattice)."""
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    phi = math.pi * (1 + 5 ** 0.5) * i
    s = np.sqrt(1 - z * z)
    return np.stack([s * np.cos(phi), s * np.sin(phi), z], axis=1).astype(np.float32)


def test_photon_power_is_the_lights_times_the_albedo_series(furnace):
    # Every photon stores Φ / n_e at each hit and survives the roulette with probability ρ at
    # unchanged power, so the stored power is Φ (1 + ρ + ρ² + …) = Φ / (1 − ρ). The number of
    # stores per photon, 1 + a geometric count, has mean 1 / (1 − ρ) = 2 and variance
    # ρ / (1 − ρ)² = 2: relative σ = sqrt(2 / n_e) / 2; the tolerance is 5σ.
    total = furnace.global_map.powers.astype(np.float64).sum(axis=0)
    expected = PHI / (1 - RHO)
    sigma = math.sqrt(2 / EMITTED) / 2 * expected
    np.testing.assert_allclose(total, expected, atol=5 * sigma)
    assert len(furnace.caustic_map) == 0 and furnace.caustic_map.positions.shape == (0, 3)
    assert furnace.stats["lights"][0]["photons_emitted"] == EMITTED


@pytest.mark.parametrize("filter, bias", [("cone", 1.0), ("box", 100 / 99)])
def test_estimate_on_the_sphere_is_the_closed_form(furnace, filter, bias):
    # Irradiance on the sphere: direct Φ / 4πR² and every bounce's ρ times it, E = Φ / (4πR²
    # (1 − ρ)). The cone filter estimates a uniform density unchanged, the box filter by
    # k / (k − 1) (photon/radiance_estimate.h); k = 100 as the scene says. One estimate of
    # k photons has relative σ ≈ 1/√k; 500 points far enough apart not to share photons average
    # to σ ≈ 0.1 / √500 = 0.45%, with the photon count's 0.22% (above): 5σ ≈ 2.5%.
    points = sphere_points(500)
    e = furnace.global_map.estimate(points, -points, filter=filter)
    assert e.shape == (500, 3) and e.dtype == np.float32
    expected = PHI / (4 * math.pi * R * R * (1 - RHO)) * bias
    assert abs(e[:, 1].mean() / expected - 1) < 0.025
    spread = e[:, 1].std() / e[:, 1].mean()
    assert 0.5 / math.sqrt(100) < spread < 2 / math.sqrt(100)
    # Photons arrive on the inside: seen from outside, none is found.
    assert furnace.global_map.estimate(points[:10], points[:10]).max() == 0


def test_nearest_equals_a_brute_force_search():
    maps = photonmap.trace_photons(photonmap.load(SOURCE_DIR / "scenes" / "furnace.json"),
                                   photons=2000, seed=5)
    positions = maps.global_map.positions.astype(np.float64)
    rng = np.random.default_rng(2)
    queries = (rng.random((50, 3)) * 2 - 1).astype(np.float32)
    indices, distances = maps.global_map.nearest(queries, 10)
    d = np.linalg.norm(queries[:, None, :].astype(np.float64) - positions[None], axis=2)
    expected = np.argsort(d, axis=1, kind="stable")[:, :10]
    assert indices.dtype == np.int64 and distances.dtype == np.float32
    np.testing.assert_array_equal(indices, expected)
    np.testing.assert_allclose(distances, np.take_along_axis(d, expected, axis=1), rtol=1e-5)
    # Within a radius: the rest padded with -1 and inf.
    indices, distances = maps.global_map.nearest(queries, 10, max_radius=0.05)
    inside = np.take_along_axis(d, expected, axis=1) <= 0.05
    np.testing.assert_array_equal(indices >= 0, inside)
    assert np.all(np.isinf(distances[~inside]))


def test_depths_count_the_events_of_each_photons_path(furnace):
    # Every photon lands on the sphere (depth 1) and survives each hit with probability ρ, so
    # depth d + 1 holds a binomial share ρ of depth d's photons: σ = sqrt(ρ(1 − ρ) / n_d); the
    # tolerance is 5σ.
    counts = np.bincount(furnace.global_map.depths)
    assert counts[0] == 0 and counts[1] == EMITTED
    for d in range(1, 6):
        assert abs(counts[d + 1] / counts[d] - RHO) < 5 * math.sqrt(RHO * (1 - RHO) / counts[d])


def test_arrays_are_views_where_the_layout_allows(furnace):
    g = furnace.global_map
    positions, powers = g.positions, g.powers
    assert positions.strides == (32, 4) and powers.strides == (32, 4)  # into 32-byte photons
    assert not positions.flags.writeable and not powers.flags.writeable
    assert positions.ctypes.data + 12 == powers.ctypes.data
    np.testing.assert_allclose(np.linalg.norm(positions, axis=1), R, rtol=1e-5)
    directions, normals = g.directions, g.normals
    np.testing.assert_allclose(np.linalg.norm(directions, axis=1), 1, rtol=1e-5)
    # Stored on the inside: normals point inward, and photons arrived from that side.
    assert np.all(np.einsum("ij,ij->i", normals, -positions) > 0.999)
    assert np.all(np.einsum("ij,ij->i", directions, normals) > 0)


def test_a_view_keeps_its_map_alive():
    maps = photonmap.trace_photons(photonmap.load(SOURCE_DIR / "scenes" / "furnace.json"),
                                   photons=1000)
    positions = maps.global_map.positions
    expected = positions.copy()
    del maps
    np.testing.assert_array_equal(positions, expected)


@pytest.mark.parametrize("call, error, message", [
    (lambda m, p: m.estimate(p.tolist(), p), TypeError, r"^points must be a numpy array, not list$"),
    (lambda m, p: m.estimate(p.astype(np.int32), p), TypeError,
     r"^points must be an array of floats, not int32$"),
    (lambda m, p: m.estimate(p[:, :2], p), ValueError, r"^points must have shape \(M, 3\), not \(4, 2\)$"),
    (lambda m, p: m.estimate(p, p[:3]), ValueError, r"^normals must have shape \(4, 3\), not \(3, 3\)$"),
    (lambda m, p: m.estimate(p, p.ravel()), ValueError, r"^normals must have shape \(4, 3\), not \(12,\)$"),
    (lambda m, p: m.estimate(p, p * 0), ValueError, r"^normals\[0\] is not a direction$"),
    (lambda m, p: m.estimate(p, p, k=0), ValueError, r"^k: must be >= 1"),
    (lambda m, p: m.estimate(p, p, filter="round"), ValueError, r"^filter: 'round' is not one of"),
    (lambda m, p: m.estimate(p, p, max_radius=-1.0), ValueError, r"^max_radius: must be > 0"),
    (lambda m, p: m.nearest(p, 0), ValueError, r"^k: must be >= 1"),
    (lambda m, p: m.nearest(p[None], 3), ValueError, r"^points must have shape \(M, 3\)"),
])
def test_argument_errors_name_the_argument(furnace, call, error, message):
    with pytest.raises(error, match=message):
        call(furnace.global_map, sphere_points(4))


def test_float64_points_are_accepted_and_empty_ones_too(furnace):
    p = sphere_points(3).astype(np.float64)
    np.testing.assert_array_equal(furnace.global_map.estimate(p, -p),
                                  furnace.global_map.estimate(p.astype(np.float32), -p))
    assert furnace.global_map.estimate(p[:0], p[:0]).shape == (0, 3)
