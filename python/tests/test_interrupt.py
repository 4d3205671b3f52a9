# KeyboardInterrupt during a render returns control within a pass or a tile, and the module
# renders on afterwards (issue 17, test 4).
import os
import signal
import threading
import time

import pytest

import photonmap

SMALL = dict(width=64, height=64, photons=20000, caustic_photons=10000, spp=1, gather_rays=16)


def interrupt_after(seconds):
    timer = threading.Timer(seconds, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    return timer


@pytest.mark.parametrize("integrator", ["photonmap", "sppm"])
def test_ctrl_c_stops_a_long_render_within_a_pass(integrator):
    scene = photonmap.load()
    options = dict(SMALL, integrator=integrator, photons_per_pass=20000) if integrator == "sppm" \
        else SMALL
    start = time.monotonic()
    photonmap.render(scene, **dict(options, passes=3))
    pass_seconds = (time.monotonic() - start) / 3
    # Far more passes than the test could wait for: only the interrupt ends it.
    timer = interrupt_after(0.5)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        photonmap.render(scene, **dict(options, passes=100000))
    waited = time.monotonic() - start - 0.5
    timer.join()
    # Within the pass in flight (or a tile of it), plus the 50 ms signal poll; the bound is
    # generous for a machine shared with other work.
    assert waited < 3 * pass_seconds + 2.0, (waited, pass_seconds)
    assert photonmap.render(scene, **SMALL).image.shape == (64, 64, 3)


def test_progress_callback_sees_the_passes():
    seen = []
    photonmap.render(photonmap.load(), progress=lambda done, total: seen.append((done, total)),
                     **dict(SMALL, passes=3))
    assert seen and seen[-1] == (3, 3)
    assert all(total == 3 and 1 <= done <= 3 for done, total in seen)


def test_an_exception_in_the_callback_stops_the_render():
    def fail(done, total):
        raise RuntimeError("stop here")
    with pytest.raises(RuntimeError, match="stop here"):
        photonmap.render(photonmap.load(), progress=fail, **dict(SMALL, passes=1000))
