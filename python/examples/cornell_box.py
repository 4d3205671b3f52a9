"""The worked example of docs/python.md: render the Cornell box, plot its caustic map's photons
over the floor, and compare the photon estimate along a line on the floor with the image.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/cornell_box.py [OUT.png]
"""
import sys

import matplotlib
matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import photonmap

scene = photonmap.load()  # the built-in Cornell box (scenes/cornell-box.json)
settings = dict(width=256, height=256, seed=1)

# 1. Render it twice with the photon mapper ("mode" selects it over SPPM, the default): in full
#    and with the global map seen directly (mode "photons"), whose pixels on the floor are ρ/π
#    times the estimate.
full = photonmap.render(scene, mode="full", **settings).image
photons_mode = photonmap.render(scene, mode="photons", spp=16, **settings).image

# 2. The same photons (same seed and counts as the renders' maps), as numpy arrays.
maps = photonmap.trace_photons(scene, **settings)
caustic = maps.caustic_map
on_floor = caustic.positions[:, 1] < 1e-3
print(f"{len(maps.global_map)} global and {len(caustic)} caustic photons, "
      f"{on_floor.sum()} of them on the floor")

# 3. A line across the floor through the glass sphere's caustic, and where it is in the image:
#    the camera of scenes/cornell-box.json (eye, look-at, up, vertical fov 39°, square image).
x = np.linspace(-0.95, 0.95, 200)
line = np.stack([x, np.zeros_like(x), np.full_like(x, 0.4)], axis=1).astype(np.float32)
up = np.tile(np.float32([0, 1, 0]), (len(x), 1))
eye, target = np.array([0, 1, 3.4]), np.array([0, 1, 0])
forward = (target - eye) / np.linalg.norm(target - eye)
right = np.cross(forward, [0, 1, 0])
right /= np.linalg.norm(right)
cam_up = np.cross(right, forward)
d = line - eye
tan_half = np.tan(np.radians(39) / 2)
sx = (d @ right) / (d @ forward) / tan_half
sy = (d @ cam_up) / (d @ forward) / tan_half
px = ((sx + 1) / 2 * settings["width"]).astype(int)
py = ((1 - sy) / 2 * settings["height"]).astype(int)

# 4. The estimate there: the floor is white, ρ = 0.75, so L = ρ E / π (eq. 6 with a Lambertian
#    f_r = ρ/π); the global map's estimate is what mode "photons" shows, the caustic map's the
#    sharper caustic that the full render adds.
rho = 0.75
global_l = rho / np.pi * maps.global_map.estimate(line, up)
caustic_l = rho / np.pi * caustic.estimate(line, up)
image_l = photons_mode[py, px]
print("image / estimate along the line (green):",
      f"{np.median(image_l[:, 1] / global_l[:, 1]):.3f} (median)")

fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
axes[0].imshow(np.clip(full, 0, 1) ** (1 / 2.2))
axes[0].plot(px, py, "c-", lw=1)
axes[0].set_title("render(): full mode, with the line")
axes[0].axis("off")
p = caustic.positions[on_floor]
power = caustic.powers[on_floor].sum(axis=1)
axes[1].scatter(p[:, 0], p[:, 2], s=0.2, c=power, cmap="inferno")
axes[1].axhline(0.4, color="c", lw=1)
axes[1].set(xlim=(-1, 1), ylim=(1, -1), aspect="equal", xlabel="x", ylabel="z",
            title=f"caustic map: {len(p)} photons on the floor")
axes[2].plot(x, image_l[:, 1], "k-", lw=1, label="image, mode photons (green)")
axes[2].plot(x, global_l[:, 1], "b--", lw=1, label="global_map.estimate × ρ/π")
axes[2].plot(x, caustic_l[:, 1], "r-", lw=1, label="caustic_map.estimate × ρ/π")
axes[2].set(xlabel="x on the floor (z = 0.4)", ylabel="radiance (W sr⁻¹ m⁻²)",
            title="along the line")
axes[2].legend(fontsize=8)
fig.tight_layout()
out = sys.argv[1] if len(sys.argv) > 1 else "cornell-box-photons.png"
fig.savefig(out, dpi=100)
print("wrote", out)
