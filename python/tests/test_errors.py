# Bad input raises the right exception with the command line's message; nothing crashes
# (issue 17, test 3).
import contextlib
import warnings

import numpy as np
import pytest

import photonmap
from conftest import SOURCE_DIR

TINY = dict(width=8, height=8, photons=2000, caustic_photons=1000, spp=1, gather_rays=4)
BAD_SCENES = sorted((SOURCE_DIR / "tests" / "data" / "cli").glob("*.json")) + sorted(
    (SOURCE_DIR / "tests" / "data" / "pbrt").glob("*.pbrt")) + [SOURCE_DIR / "tests" / "data" /
                                                                 "bad-trailing-comma.json"]


def cli_error(stderr):
    lines = [line for line in stderr.splitlines() if line.startswith("photonmap: error: ")]
    return lines[0][len("photonmap: error: "):] if lines else None


@pytest.mark.parametrize("path", BAD_SCENES, ids=lambda p: p.name)
def test_scene_errors_are_the_command_lines(tmp_path, cli, path):
    args = []
    for key, value in TINY.items():
        args += ["--" + key.replace("_", "-"), value]
    code, err = cli("render", path, "-o", tmp_path / "out.pfm", "-q", *args)
    message = cli_error(err)
    assert (code == 0) == (message is None), err
    if message is None:  # the command line renders it: so does the module
        with warnings.catch_warnings(record=True) as issued:
            warnings.simplefilter("always")
            photonmap.render(photonmap.load(path), **TINY)
        assert len(issued) == err.count("warning: ")
        return
    with pytest.raises(photonmap.Error) as raised:
        with warnings_ignored():
            photonmap.render(photonmap.load(path), **TINY)
    assert str(raised.value) == message
    # Reading errors are SceneError (a photonmap.Error); building the scene's are Error.
    try:
        with warnings_ignored():
            photonmap.load(path)
    except photonmap.SceneError as e:
        assert str(e) == message


@contextlib.contextmanager
def warnings_ignored():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        yield


def test_load_errors():
    with pytest.raises(photonmap.SceneError, match=r"^missing\.json: cannot open scene file"):
        photonmap.load("missing.json")
    with pytest.raises(photonmap.SceneError, match=r"^<dict>:2:13: camera: missing 'position'$"):
        photonmap.load({"camera": {"fov": 40}})
    with pytest.raises(photonmap.SceneError, match="is a directory"):
        photonmap.load(SOURCE_DIR)
    with pytest.raises(TypeError, match="load\\(\\) takes a path, a dict or None, not int"):
        photonmap.load(3)
    with pytest.raises(ValueError):  # json.dumps refuses NaN: the JSON schema has none
        photonmap.load({"camera": {"fov": float("nan")}})
    assert issubclass(photonmap.SceneError, photonmap.Error)
    assert issubclass(photonmap.Error, RuntimeError)


@pytest.mark.parametrize("options, error, message", [
    (dict(spp=0), ValueError, r"^spp: '0' is not an integer in \[1, 65536\]$"),
    (dict(spp=2.0), TypeError, r"^spp must be an int, not float$"),
    (dict(spp=True), TypeError, r"^spp must be an int, not bool$"),
    (dict(max_radius=-1), ValueError, r"^max_radius: '-1' is not a finite number > 0$"),
    (dict(max_radius=float("nan")), ValueError, r"^max_radius: 'nan'"),
    (dict(alpha=1.0), ValueError, r"^alpha: '1' is not a number in \(0, 1\)$"),
    (dict(seed=-1), ValueError, r"^seed: '-1' is not an integer >= 0$"),
    (dict(mode="wrong"), ValueError, r"^mode: 'wrong' is not one of full, photons$"),
    (dict(mode=1), TypeError, r"^mode must be a str, not int$"),
    (dict(no_precompute=1), TypeError, r"^no_precompute must be a bool, not int$"),
    (dict(bogus=1), TypeError, r"unexpected keyword argument 'bogus'"),
    (dict(progress=3), TypeError, r"^progress must be None, a bool or a callable, not int$"),
    (dict(max_memory=1000), photonmap.Error, r"needs an estimated"),
])
def test_option_errors_name_the_option(options, error, message):
    with pytest.raises(error, match=message):
        photonmap.render(photonmap.load(), **dict(TINY, **options))


def test_an_option_the_integrator_does_not_read_is_a_warning():
    with pytest.warns(UserWarning, match=r"^photons_per_pass is not read by "
                                         r"integrator='photonmap': ignored$"):
        photonmap.render(photonmap.load(), **dict(TINY, photons_per_pass=10))
    with pytest.warns(UserWarning, match=r"^k is not read by integrator='sppm': ignored$"):
        photonmap.render(photonmap.load(), width=8, height=8, integrator="sppm", passes=1,
                         photons_per_pass=100, k=10)


def test_numpy_scalars_are_numbers():
    image = photonmap.render(photonmap.load(), **dict(TINY, spp=np.int64(1),
                                                     max_radius=np.float32(0.2))).image
    assert image.shape == (8, 8, 3)


def test_image_errors(tmp_path):
    with pytest.raises(ValueError, match=r"^image must have shape \(H, W, 3\), not \(4, 4\)$"):
        photonmap.write(tmp_path / "x.pfm", np.zeros((4, 4)))
    with pytest.raises(TypeError, match="image must be an array, not int"):
        photonmap.write(tmp_path / "x.pfm", 3)
    with pytest.raises(photonmap.Error, match="x.bmp"):
        photonmap.write(tmp_path / "x.bmp", np.zeros((4, 4, 3)))
    with pytest.raises(photonmap.Error, match="missing.exr"):
        photonmap.read(tmp_path / "missing.exr")
    with pytest.raises(ValueError, match="a is 4x4 but b is 5x4: compare needs images of one size"):
        photonmap.compare(np.zeros((4, 4, 3)), np.zeros((4, 5, 3)))
    with pytest.raises(ValueError, match="clamp"):
        photonmap.compare(np.zeros((4, 4, 3)), np.zeros((4, 4, 3)), clamp=0)
    assert not (tmp_path / "x.pfm").exists()
