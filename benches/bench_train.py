"""Python-level benchmark of the coupled run: the default scenario (or a shortened one) with
the explicit and the implicit integrator back to back.

For each integrator it reports the median and the spread of several in-process runs of
``monorail.simulate`` (the model built and run, the GIL released), one whole-process run
(``python -c`` importing the package and running, as a user's script would), the real-time
factor (simulated seconds per wall second), the steps per second, and the ratio of the
implicit to the explicit median measured in the same invocation (these machines are noisy:
compare ratios, not absolute times, across runs).

Run: ``python benches/bench_train.py [--repeat N] [--t-end T] [--integrators zhai newmark]``.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

import monorail


def scenario(integrator: str, t_end: float | None) -> monorail.Scenario:
    """The default scenario with `integrator`, shortened to `t_end` seconds if given."""
    solver: dict[str, object] = {"integrator": integrator}
    if t_end is not None:
        solver["t_end"] = t_end
    return monorail.Scenario.default().replace(solver=solver)


def in_process(s: monorail.Scenario, repeat: int) -> tuple[list[float], float, int]:
    """Wall times of `repeat` runs of `s`, the simulated time and the number of steps."""
    times = []
    result = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = monorail.simulate(s)
        times.append(time.perf_counter() - t0)
    assert result is not None
    simulated = float(result.t[-1] - result.t[0])
    dt = s.step
    return times, simulated, round(simulated / dt)


def whole_process(s: monorail.Scenario) -> float:
    """Wall time of one fresh interpreter importing monorail and running `s`."""
    code = (
        "import json, sys, monorail; "
        "monorail.simulate(monorail.Scenario.from_dict(json.loads(sys.argv[1])))"
    )
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code, s.to_json()], check=True)
    return time.perf_counter() - t0


def main() -> None:
    """Time each integrator and print the table."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repeat", type=int, default=3, help="in-process runs (>= 1)")
    parser.add_argument("--t-end", type=float, default=None, help="simulated time (s)")
    parser.add_argument("--integrators", nargs="+", default=["zhai", "newmark"])
    args = parser.parse_args()
    if args.repeat < 1:
        parser.error("--repeat must be >= 1")
    medians: dict[str, float] = {}
    print(f"monorail {monorail.__version__}: default scenario, {args.repeat} in-process runs")
    header = "integrator   median (s)  min-max (s)      process (s)  real-time  steps/s"
    print(header)
    for name in args.integrators:
        s = scenario(name, args.t_end)
        times, simulated, steps = in_process(s, args.repeat)
        med = statistics.median(times)
        medians[name] = med
        proc = whole_process(s)
        print(
            f"{name:<12} {med:10.3f}  {min(times):6.3f}-{max(times):<8.3f} {proc:11.3f}"
            f"  {simulated / med:8.1f}x  {steps / med:8.0f}"
        )
    if "zhai" in medians:
        for name, med in medians.items():
            if name != "zhai":
                print(f"{name} / zhai: {med / medians['zhai']:.2f}x (same invocation)")


if __name__ == "__main__":
    main()
