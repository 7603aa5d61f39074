"""Contact events of the default run against the step: for each step the number of contact
losses, of events (losses and regains), the time off contact summed over every tire, and
their differences from the smallest step, with the wall time.

It is the table behind docs/performance.md, "Contact events against the step" (the definition
of a loss, its 5 ms hold and the interpolated ends: docs/evaluation.md, "Tires").

Run: ``python benches/contact_events.py [--dts 2e-3 1e-3 ...] [--integrator zhai]
[--workers 1]``.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import time

import monorail

DEFAULT_STEPS = [2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5]


def run(args: tuple[str, float]) -> dict[str, float]:
    """Loss count, event count, time off contact (s) and wall time of one default run."""
    integrator, dt = args
    s = monorail.Scenario.default().replace(
        solver={"integrator": integrator, "dt": dt, "output_rate": min(1000.0, 1.0 / dt)}
    )
    t0 = time.perf_counter()
    r = monorail.simulate(s)
    wall = time.perf_counter() - t0
    cars = r.indices()["cars"].values()
    return {
        "dt": dt,
        "wall": wall,
        "losses": sum(c["contact_loss_events"] for c in cars),
        "events": len(r.events),
        "off": sum(c["contact_loss_time"] for c in cars),
    }


def main() -> None:
    """Run the ladder and print the table."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dts", type=float, nargs="+", default=DEFAULT_STEPS)
    p.add_argument("--integrator", default="zhai")
    p.add_argument("--workers", type=int, default=1)
    a = p.parse_args()
    steps = sorted(a.dts, reverse=True)
    with concurrent.futures.ProcessPoolExecutor(a.workers) as pool:
        rows = list(pool.map(run, [(a.integrator, dt) for dt in steps]))
    ref = rows[-1]
    print(f"{a.integrator}, reference dt = {ref['dt']:g} s")
    print(
        "| dt (s) | losses | events | time off contact (s) | losses vs ref | time off vs ref "
        "| wall (s) |"
    )
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        dn = r["losses"] / ref["losses"] - 1.0
        do = r["off"] / ref["off"] - 1.0
        print(
            f"| {r['dt']:g} | {r['losses']:d} | {r['events']:d} | {r['off']:.4f} | "
            f"{dn:+.1%} | {do:+.2%} | {r['wall']:.1f} |"
        )


if __name__ == "__main__":
    main()
