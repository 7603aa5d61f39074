"""How the cost of a run grows with the model: wall time of the default scenario (Zhai, default
step) against the number of cars, of spans, of modes per direction, and the simulated length,
one parameter at a time, each point the median of ``--repeat`` in-process runs.

It prints a table (wall time, time per step, per-step time relative to the default model) and,
with ``--plot FILE``, draws the four curves (``docs/figures/cost-growth.png``). Times depend on
the machine; compare the ratios.

Run: ``python benches/cost_growth.py [--repeat 2] [--t-end 10] [--plot FILE]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import monorail

# One parameter at a time; every other field as in the default scenario, t_end fixed.
SWEEPS: dict[str, tuple[str, str, list[int | float]]] = {
    "cars": ("train", "cars", [1, 2, 3, 4, 5, 6]),
    "spans": ("route", "n_spans", [1, 2, 5, 10, 20, 40]),
    "modes per direction": ("route", "n_modes", [2, 5, 10, 20, 40]),
    "simulated time (s)": ("solver", "t_end", [5.0, 10.0, 20.0, 40.0]),
}


def timed(s: monorail.Scenario, repeat: int) -> tuple[float, int]:
    """Median wall time of `repeat` runs of `s` and its number of steps."""
    walls = []
    steps = 0
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = monorail.simulate(s)
        walls.append(time.perf_counter() - t0)
        steps = round(float(r.t[-1] - r.t[0]) / r.step)
    return statistics.median(walls), steps


def main() -> None:
    """Run the four sweeps, print the table, draw the figure when asked."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeat", type=int, default=2)
    p.add_argument("--t-end", type=float, default=10.0)
    p.add_argument("--plot", type=str, default=None)
    a = p.parse_args()
    base = monorail.Scenario.default().replace(solver={"t_end": a.t_end})
    ref_wall, ref_steps = timed(base, a.repeat)
    ref_per_step = ref_wall / ref_steps
    print(
        f"default model, t_end = {a.t_end:g} s: {ref_wall:.3f} s, {1e6 * ref_per_step:.1f} us/step"
    )
    print(
        f"{'parameter':<22} {'value':>7} {'wall (s)':>9} {'us/step':>8} {'per step / default':>19}"
    )
    results: dict[str, list[tuple[float, float, float]]] = {}
    for label, (section, field, values) in SWEEPS.items():
        results[label] = []
        for v in values:
            wall, steps = timed(base.replace(**{section: {field: v}}), a.repeat)
            per_step = wall / steps
            results[label].append((float(v), wall, per_step))
            print(
                f"{label:<22} {v:>7g} {wall:>9.3f} {1e6 * per_step:>8.1f} "
                f"{per_step / ref_per_step:>19.2f}"
            )
    if a.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 4, figsize=(14, 3.4), constrained_layout=True)
        for ax, (label, rows) in zip(axes, results.items(), strict=True):
            x = [r[0] for r in rows]
            ax.plot(x, [r[1] for r in rows], "o-", label="wall time (s)")
            ax.set_xlabel(label)
            ax.set_ylabel("wall time (s)")
            ax.grid(alpha=0.3)
            ax2 = ax.twinx()
            ax2.plot(x, [1e6 * r[2] for r in rows], "s--", color="tab:orange", label="per step")
            ax2.set_ylabel("time per step (us)")
            ax2.set_ylim(bottom=0)
            ax.set_ylim(bottom=0)
        axes[0].legend(
            handles=axes[0].get_lines()
            + [plt.Line2D([], [], ls="--", marker="s", color="tab:orange")],
            labels=["wall time (s)", "time per step (us)"],
            loc="upper left",
            fontsize=8,
        )
        fig.suptitle(
            f"Cost growth, Zhai at the default step, t_end = {a.t_end:g} s (others default)"
        )
        fig.savefig(a.plot, dpi=110)


if __name__ == "__main__":
    main()
