#!/usr/bin/env python3
"""Runs a GridFuse session from Python, cycle by cycle, and plots its maps with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/run_session.py \
        configs/thesis_lab.yaml --out out/py-lab

Writes the usual outputs into --out and maps.png beside them: each fusion instance's global map
(occupied black, free white, unknown grey) in metres of the map frame, with the robot's path.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import gridfuse  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("session", help="session file (YAML)")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--cycles", type=int, help="stop after this many fusion cycles")
    ap.add_argument("--fusion", nargs="*", help="fusion instances to plot (default: up to 4)")
    args = ap.parse_args(argv)

    overrides = {"session.end.cycles": args.cycles} if args.cycles else None
    s = gridfuse.Session(args.session, overrides=overrides)
    while s.step():
        if s.cycle % 10 == 0:
            occupied = {f: int((s.global_map(f) > 0).sum()) for f in s.fusions[:3]}
            print(f"cycle {s.cycle}: occupied cells {occupied}")
    print(f"{s.name}: {s.cycle} cycles, ended by {s.result['end_reason']}")
    s.write(args.out, force=True)

    names = args.fusion or s.fusions[:4]
    fig, axes = plt.subplots(1, len(names), figsize=(4 * len(names), 4), squeeze=False)
    path = np.array(s.path()) / 100.0  # cm -> m
    for ax, name in zip(axes[0], names):
        grid, g = s.global_map(name), s.geometry(name)
        # [i, j] is (X, Y): show X to the right, Y up
        picture = np.where(grid > 0, 0.0, np.where(grid < 0, 1.0, 0.6)).T
        x0, y0 = (v / 100.0 for v in g["origin_cm"])
        c = g["cell_cm"] / 100.0
        extent = (x0, x0 + c * grid.shape[0], y0, y0 + c * grid.shape[1])
        ax.imshow(picture, origin="lower", extent=extent, cmap="gray", vmin=0, vmax=1,
                  interpolation="nearest")
        if len(path):
            ax.plot(path[:, 0], path[:, 1], color="tab:red", linewidth=1)
        ax.set_title(name)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    fig.tight_layout()
    picture = os.path.join(args.out, "maps.png")
    fig.savefig(picture, dpi=100)
    print(f"maps: {picture}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
