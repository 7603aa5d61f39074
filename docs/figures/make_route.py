"""Draw a mixed route's mode shapes for docs/route.md.

Run from the repository root after installing the package and matplotlib:
``python docs/figures/make_route.py`` writes ``docs/figures/route-modes.png``: the first three
vertical modes of a route of a 22 m simply supported span and a girder continuous over three
30 m spans on elastic bearings, each beam's shapes drawn over its own stretch of the route.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from monorail.beam import Girder, Section

#: The default beam's solid 0.85 x 1.5 m C55 section, 2 % damping.
SECTION = Section.rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02)
#: Elastic bearings: the paper's damping, a stiffness soft enough to show in the shapes.
BEARINGS = {"vertical_stiffness": 2e9, "vertical_damping": 1e4}


def main() -> None:
    """Write the figure."""
    # The span as a one-span girder on rigid bearings: its finite-element shapes are the
    # closed-form sines within the elements' accuracy (docs/girders.md).
    span = Girder([22.0], SECTION, n_modes=3)
    girder = Girder([30.0, 30.0, 30.0], SECTION, n_modes=3, bearings=BEARINGS)
    fig, axes = plt.subplots(2, 1, figsize=(10.5, 6), constrained_layout=True, sharex=True)
    start = 0.0
    for ax, (name, beam) in zip(
        axes, (("22 m span", span), ("3 x 30 m continuous girder", girder)), strict=True
    ):
        x = np.linspace(0.0, beam.length, 601)
        for mode, f in enumerate(beam.frequencies("vertical")[:3], start=1):
            w = beam.mode_shape("vertical", mode, x)
            # Mass-normalised shapes of different beams differ in scale: each drawn to a
            # peak of 1, its sign making the first lobe positive.
            w = w / w[np.argmax(np.abs(w))]
            ax.plot(start + x, w, lw=1.2, label=f"mode {mode}: {f:.2f} Hz")
        supports = np.concatenate(([0.0], np.cumsum(beam.spans)))
        ax.plot(start + supports, np.zeros_like(supports), "k^", ms=8, label="supports")
        ax.axhline(0.0, color="0.7", lw=0.6)
        ax.set(ylabel="vertical shape (-)", title=name)
        ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
        start += beam.length
    axes[-1].set_xlabel("station along the route (m)")
    fig.suptitle("Vertical modes of a mixed route (girder on 2e9 N/m bearings)")
    out = Path(__file__).with_name("route-modes.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
