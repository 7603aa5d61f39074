"""Draw the default scenario's alignment for docs/alignment.md.

Run from the repository root after installing the package and matplotlib:
``python docs/figures/make_alignment.py`` writes ``docs/figures/default-alignment.png``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import monorail
from monorail import plot


def main() -> None:
    """Write the figure."""
    a = monorail.Scenario.default().alignment()
    s = np.linspace(-20.0, 240.0, 2601)
    # Points at the same station share one label ("ZH = SCP" for D = 0), as in monorail.plot.
    pts: dict[str, float] = {}
    for name, st in sorted(a.points().items(), key=lambda kv: (kv[1], kv[0].startswith("SCP"))):
        same = [k for k, v in pts.items() if abs(v - st) < 1e-9]
        if same:
            pts[f"{same[0]} = {name}"] = pts.pop(same[0])
        else:
            pts[name] = st
    xyh = a.plan(s)
    fig, ax = plt.subplots(2, 2, figsize=(10, 7), constrained_layout=True)
    ax[0, 0].plot(xyh[:, 0], xyh[:, 1], "k-")
    for name, st in pts.items():
        p = a.plan([st])[0]
        ax[0, 0].plot(p[0], p[1], "o", color="C3" if "SCP" in name else "C0")
        ax[0, 0].annotate(
            name, (p[0], p[1]), textcoords="offset points", xytext=(-6, 5), ha="right"
        )
    ax[0, 0].set(xlabel="X (m)", ylabel="Y (m)", title="Plan", aspect="equal")
    ax[0, 1].plot(s, a.elevation(s), "k-")
    ax[0, 1].set(xlabel="s (m)", ylabel="elevation (m)", title="Profile (grade 0 -> 6 %)")
    ax[1, 0].plot(s, 1e3 * a.curvature(s), "k-")
    ax[1, 0].set(xlabel="s (m)", ylabel="curvature (1/km)", title="Curvature (R = 100 m, left)")
    ax[1, 1].plot(s, plot.superelevation(a, s), "k-")
    ax[1, 1].set(
        xlabel="s (m)",
        ylabel="superelevation (%)",
        title="Superelevation (> 0: outer side raised, as cant_percent)",
    )
    for axis in (ax[0, 1], ax[1, 0], ax[1, 1]):
        # Staggered label heights: neighbouring labels do not run into each other.
        for i, (name, st) in enumerate(pts.items()):
            axis.axvline(st, color="C3" if "SCP" in name else "C0", lw=0.8, ls="--")
            y = 0.99 - 0.07 * (i % 2)
            axis.text(st, y, f" {name}", transform=axis.get_xaxis_transform(), va="top", fontsize=8)
    fig.suptitle("Default scenario: the paper's compound case (D = 0: SCP at ZH)")
    out = Path(__file__).with_name("default-alignment.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
