#!/usr/bin/python3
"""Error against time (issue 14): the clamped RMSE of each integrator at each time budget,
log-log, one panel per scene, from bench/equal_time.sh runs at several budgets.

usage: bench/plot_error_time.py OUT.png DIR [DIR...]
  each DIR is an equal_time.sh OUTDIR (DIR/SCENE/NAME.compare.json, DIR/SCENE/NAME.time), as
  `for t in 7.5 15 30 60; do bench/equal_time.sh build/photonmap SCENES /tmp/evt/$t $t; done`
  leaves them. The time axis is each render's measured wall time.
"""
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import NullFormatter, ScalarFormatter  # noqa: E402


def points(dirs):
    """{scene: {integrator: [(seconds, clamped RMSE)]}} over every DIR."""
    out = {}
    for d in dirs:
        for compare in sorted(pathlib.Path(d).glob("*/*.compare.json")):
            scene, name = compare.parent.name, compare.name.removesuffix(".compare.json")
            time = compare.with_name(name + ".time")
            if not time.exists():
                continue
            rmse = json.loads(compare.read_text())["clamped_rmse"]
            out.setdefault(scene, {}).setdefault(name, []).append(
                (float(time.read_text()), rmse))
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    data = points(sys.argv[2:])
    if not data:
        sys.exit("no DIR/SCENE/NAME.compare.json with its .time found")
    fig, axes = plt.subplots(1, len(data), figsize=(4.2 * len(data), 3.6), squeeze=False)
    for ax, (scene, curves) in zip(axes[0], sorted(data.items())):
        for name, pts in sorted(curves.items()):
            pts.sort()
            ax.loglog([t for t, _ in pts], [e for _, e in pts], "o-", label=name)
        ax.set_title(scene)
        ax.set_xticks([t for t in (5, 10, 20, 40, 80, 160, 320) if t <= 1.5 * max(
            t for pts in curves.values() for t, _ in pts)])
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("clamped RMSE")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[1], dpi=110)


if __name__ == "__main__":
    main()
