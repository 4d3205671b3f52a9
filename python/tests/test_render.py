# photonmap.render against the command line: the same options and seed give the same image,
# bit for bit (issue 17, test 1); read, write and compare against `photonmap compare`.
import json

import numpy as np
import pytest

import photonmap

TINY = dict(width=64, height=48, photons=20000, caustic_photons=10000, spp=2, seed=7)


def cli_args(options):
    args = []
    for key, value in options.items():
        args += ["--" + key.replace("_", "-"), value]
    return args


@pytest.mark.parametrize("scene, extra", [
    (None, {}),
    (None, dict(mode="photons", k=40)),
    (None, dict(integrator="sppm", passes=3, photons_per_pass=5000)),
    (None, dict(integrator="path", passes=2)),
    ("scenes/caustic.json", dict(caustic_filter="gaussian", filter="mitchell")),
])
def test_render_equals_the_command_lines_pfm(tmp_path, cli, source_dir, scene, extra):
    options = dict(TINY, **extra)
    out = tmp_path / "cli.pfm"
    stats = tmp_path / "stats.json"
    args = ([source_dir / scene] if scene else []) + ["-o", out, "-q", "--stats", stats]
    code, err = cli("render", *args, *cli_args(options))
    assert code == 0, err
    result = photonmap.render(photonmap.load(source_dir / scene if scene else None), **options)
    assert result.image.dtype == np.float32
    assert result.image.shape == (48, 64, 3)
    expected = photonmap.read(out)
    assert np.array_equal(result.image, expected)  # bit for bit
    assert set(result.stats) == set(json.loads(stats.read_text()))


def test_image_is_top_row_first_and_owns_its_memory():
    scene = photonmap.load({
        "camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40,
                   "width": 8, "height": 8},
        "materials": {"white": {"diffuse": [0.8, 0.8, 0.8]}},
        # A light above the axis, seen directly: only the top rows are bright.
        "shapes": [{"type": "sphere", "center": [0, 0.5, 0], "radius": 0.2, "material": "white"}],
        "lights": [{"type": "point", "position": [0, 3, 3], "power": [100, 100, 100]}],
    })
    image = photonmap.render(scene, photons=1000, caustic_photons=0, spp=4).image
    assert image[:4].sum() > 0 and image[6:].sum() == 0
    assert image.base is not None and image.flags.c_contiguous


def test_write_read_round_trip_and_compare_match_the_command_line(tmp_path, cli):
    rng = np.random.default_rng(1)
    a = rng.random((20, 30, 3), dtype=np.float32)
    b = a * np.float32(1.1)
    photonmap.write(tmp_path / "a.pfm", a)
    photonmap.write(tmp_path / "b.exr", b)
    photonmap.write(tmp_path / "a.png", a)
    assert np.array_equal(photonmap.read(tmp_path / "a.pfm"), a)
    assert (tmp_path / "a.png").stat().st_size > 0
    # 8-bit sRGB: half a code is at most 0.0047 in linear (io/image_io.h).
    assert np.allclose(photonmap.read(tmp_path / "a.png"), a, atol=0.005)
    code, err = cli("compare", tmp_path / "a.pfm", tmp_path / "b.exr", "--json",
                    tmp_path / "c.json")
    assert code == 0, err
    expected = json.loads((tmp_path / "c.json").read_text())
    assert photonmap.compare(tmp_path / "a.pfm", tmp_path / "b.exr") == expected
    from_arrays = photonmap.compare(a, photonmap.read(tmp_path / "b.exr"))
    for key in expected:
        if key not in ("a", "b", "image_a", "image_b"):
            assert from_arrays[key] == expected[key], key


def test_options_are_the_command_lines():
    # One table (render/render_options.h): every option of render() is one of `photonmap
    # render`, and help(photonmap.render) describes it.
    import subprocess
    from conftest import CLI
    text = subprocess.run([str(CLI), "render", "--help"], capture_output=True, text=True).stdout
    for option in photonmap.options():
        assert "--" + option["name"] + " " in text, option["name"]
        assert option["description"] in photonmap.render.__doc__
