"""Monte Carlo throughput: samples per second of the default scenario on 1 and 2 threads.

Usage::

    python benches/bench_monte_carlo.py [--samples 8] [--threads 1 2] [--estimate 1000]

Runs one study per thread count back to back in this process (the same samples each time:
the study's table must come out bitwise identical, which is checked), and reports the wall
time, samples per second, the scaling efficiency against one thread
(``rate(k) / (k * rate(1))``) and the time ``--estimate`` samples would take at the best
rate. Ratios from one invocation are what to compare: these machines are shared and noisy.
"""

from __future__ import annotations

import argparse
import os
import resource
import time

import numpy as np

import monorail


def main() -> None:
    """Time the studies and print the table."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=8, help="samples per study (8)")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="thread counts")
    parser.add_argument("--estimate", type=int, default=1000, help="samples to extrapolate to")
    parser.add_argument("--t-end", type=float, help="shorten the scenario (s)")
    args = parser.parse_args()
    scenario = monorail.Scenario.default()
    if args.t_end:
        scenario = scenario.replace(solver={"t_end": args.t_end})
    print(f"monorail {monorail.__version__}, {os.cpu_count()} cores, {args.samples} samples")
    rates: dict[int, float] = {}
    reference = None
    for k in args.threads:
        t0 = time.perf_counter()
        r = monorail.monte_carlo(scenario, args.samples, seed=0, workers=k, progress=False)
        wall = time.perf_counter() - t0
        rates[k] = args.samples / wall
        table = r.indices.to_numpy()
        if reference is None:
            reference = table
        identical = np.array_equal(table.view(np.uint64), reference.view(np.uint64))
        eff = rates[k] / (k * rates[args.threads[0]]) * args.threads[0]
        print(
            f"threads {k}: {wall:7.2f} s, {rates[k]:.3f} samples/s, "
            f"efficiency vs {args.threads[0]} thread(s) {100 * eff:5.1f} %, "
            f"table bitwise identical: {identical}, failed {len(r.failed)}"
        )
    best = max(rates.values())
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"{args.estimate} samples at {best:.3f} samples/s: {args.estimate / best / 60:.1f} min; "
        f"peak memory {peak:.0f} MB"
    )


if __name__ == "__main__":
    main()
