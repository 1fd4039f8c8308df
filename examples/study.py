#!/usr/bin/env python3
"""A parameter study with equibal's Python module: the paper's slider-crank with the coupler length from
0.30 to 0.60 m and nu from 0 to 1, every design balanced on all cores, and the optimum's objective (Eq. 8)
and its peak reductions drawn with matplotlib into study.png beside this script (or where --out says).

    PYTHONPATH=build/python python3 examples/study.py
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import equibal

LENGTHS = np.linspace(0.30, 0.60, 13)  # coupler length l2 [m]
NUS = np.linspace(0.0, 1.0, 11)        # the weight of the shaking moment in Eq. 8
SERIES = {"torque": "shaking torque", "force_x": "shaking force x", "force_y": "shaking force y"}


def study(lengths=LENGTHS, nus=NUS, threads=0):
    """The optimum's objective and peak reductions [%] on the grid, one row per nu, one column per length."""
    paper = equibal.paper()
    designs = [paper.with_values({"mechanism.coupler_length": float(l), "balancing.nu": float(nu)})
               for nu in nus for l in lengths]
    solutions = equibal.solve_many(designs, threads=threads)
    shape = (len(nus), len(lengths))
    objective = np.array([s.balanced.objective for s in solutions]).reshape(shape)
    # None: a rise from zero to rounding, which has no ratio
    reduction = {k: np.array([np.nan if s.reduction_percent[k] is None else s.reduction_percent[k]
                              for s in solutions]).reshape(shape) for k in SERIES}
    return objective, reduction


def draw(lengths, nus, objective, reduction, path):
    fig, axes = plt.subplots(2, 2, figsize=(9, 6.4), sharex=True, sharey=True, constrained_layout=True)
    panels = [("objective", "optimum's objective f (Eq. 8)", objective, "viridis")] + [
        (k, f"peak {words} reduction [%]", reduction[k], "magma") for k, words in SERIES.items()]
    for ax, (key, title, values, cmap) in zip(axes.flat, panels):
        # At nu = 1 the shaking moment can vanish: an objective of zero to rounding (1e-28), drawn as the
        # colour bar's bottom, 1e-6 of the largest value
        norm = matplotlib.colors.LogNorm(vmin=np.nanmax(values) * 1e-6, clip=True) if key == "objective" else None
        mesh = ax.pcolormesh(lengths, nus, values, shading="nearest", cmap=cmap, norm=norm)
        fig.colorbar(mesh, ax=ax, extend="min" if key == "objective" else "neither")
        ax.set_title(title, fontsize=10)
    for ax in axes[1]:
        ax.set_xlabel("coupler length $l_2$ [m]")
    for ax in axes[:, 0]:
        ax.set_ylabel(r"$\nu$")
    fig.suptitle(f"The paper's slider-crank balanced at {objective.size} designs (equibal.solve_many)", fontsize=11)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path(__file__).with_name("study.png"))
    out = parser.parse_args().out
    objective, reduction = study()
    draw(LENGTHS, NUS, objective, reduction, out)
    best = np.unravel_index(np.nanargmax(reduction["torque"]), objective.shape)
    print(f"wrote {out}: {objective.size} designs; the largest peak torque reduction, "
          f"{reduction['torque'][best]:.2f} %, at l2 = {LENGTHS[best[1]]:.3f} m, nu = {NUS[best[0]]:.1f}")


if __name__ == "__main__":
    main()
