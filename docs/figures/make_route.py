"""Draw a mixed route's mode shapes and a joint crossing's tire forces for docs/route.md.

Run from the repository root after installing the package and matplotlib:
``python docs/figures/make_route.py`` writes ``docs/figures/route-modes.png``: the first three
vertical modes of a route of a 22 m simply supported span and a girder continuous over three
30 m spans on elastic bearings, each beam's shapes drawn over its own stretch of the route;
and ``docs/figures/joint-crossing.png``: a head car's front running tire crossing the joints
of that route, with and without a 3 mm step, on straight smooth track.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import monorail
from monorail.beam import Girder, Section

#: The default beam's solid 0.85 x 1.5 m C55 section, 2 % damping.
SECTION = Section.rectangle(0.85, 1.5, 35.5e9, 0.2, 2600.0, 0.02)
#: Elastic bearings: the paper's damping, a stiffness soft enough to show in the shapes.
BEARINGS = {"vertical_stiffness": 2e9, "vertical_damping": 1e4}


def modes() -> None:
    """Write the mode-shape figure."""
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


def joint_crossing() -> None:
    """Write the joint-crossing figure."""
    route = {
        "approach": 10.0,
        "exit": 0.0,
        "n_modes": 6,
        "girders": [{"spans": [22.0]}, {"spans": [30.0, 30.0, 30.0]}],
        "bearings": BEARINGS,
    }
    base = monorail.Scenario.default().replace(
        train={"cars": 1},
        alignment={"kind": "straight"},
        irregularity={"enabled": False},
        solver={"dt": 2.5e-4},
        route=route,
    )
    tire = "MCF.bogie1.running.front_left"
    fig, ax = plt.subplots(figsize=(10, 4.5), constrained_layout=True)
    for label, joints in (
        ("gap 20 mm, no step", {"enabled": True, "gap": 0.02}),
        (
            "gap 20 mm, step 3 mm alternating (up onto the span, down onto the girder, up)",
            {"enabled": True, "gap": 0.02, "step": 0.003},
        ),
    ):
        r = monorail.simulate(base.replace(route={**route, "joints": joints}))
        ax.plot(r.t, r.channel(f"{tire}.force") / 1e3, lw=0.9, label=label)
    for t in r.joint_crossings(tire):
        ax.axvline(t, color="0.6", lw=0.8, ls="--")
    ax.set(
        xlabel="t (s)",
        ylabel="radial force (kN)",
        title=f"{tire} over the joints of a span and a continuous girder (dashed: crossings)",
    )
    ax.legend(fontsize=8, loc="lower right")
    out = Path(__file__).with_name("joint-crossing.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


def main() -> None:
    """Write both figures."""
    modes()
    joint_crossing()


if __name__ == "__main__":
    main()
