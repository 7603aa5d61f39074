"""What writing a run's outputs costs: ``monorail run`` against ``monorail run --out DIR``.

Usage: ``python benches/bench_outputs.py [SCENARIO.toml] [--repeat N]``.

In one invocation, on the installed build: each command as a subprocess, ``--repeat`` times
(median wall time; peak RSS of each child from ``resource.getrusage(RUSAGE_CHILDREN)``, whose
``ru_maxrss`` is the largest child's so far, so each child runs from a fresh helper process),
then in this process ``Result.to_xarray()`` (the first call, which imports xarray's lazy
parts, and the median of the rest) and ``Result.to_netcdf()``. Prints the figures and the
ratios of ``--out`` to a plain run. The peak PSS of each command's process tree (sampled
every 10 ms) counts a forked child's shared pages once.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# Runs one command and reports its wall time, its own peak RSS, and (on Linux) the peak of
# the proportional set size summed over the command and its children, sampled every 10 ms:
# `run --out` forks a child for figures, whose pages are mostly the parent's, shared (RSS
# counts them in both processes; PSS splits them between the two). A fresh process per
# command, so RUSAGE_CHILDREN holds that command alone.
_CHILD = """
import json, os, resource, subprocess, sys, time

def tree_pss(pid):
    total, stack = 0, [pid]
    while stack:
        p = stack.pop()
        try:
            with open(f"/proc/{p}/smaps_rollup") as f:
                total += next(int(l.split()[1]) for l in f if l.startswith("Pss:"))
            for task in os.listdir(f"/proc/{p}/task"):
                with open(f"/proc/{p}/task/{task}/children") as f:
                    stack += [int(c) for c in f.read().split()]
        except (OSError, StopIteration, ValueError):
            pass
    return total

t = time.perf_counter()
child = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL)
pss = 0
while child.poll() is None:
    pss = max(pss, tree_pss(child.pid))
    time.sleep(0.01)
wall = time.perf_counter() - t
if child.returncode:
    sys.exit(child.returncode)
rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss  # KiB on Linux
print(json.dumps({"wall": wall, "rss_mb": rss / 1024, "pss_mb": pss / 1024}))
"""


def measure(command: list[str]) -> dict[str, float]:
    p = subprocess.run(
        [sys.executable, "-c", _CHILD, *command], capture_output=True, text=True, check=True
    )
    return json.loads(p.stdout)


def run_commands(scenario: list[str], repeat: int) -> dict[str, dict[str, float]]:
    base = [sys.executable, "-m", "monorail", "run", *scenario, "--quiet"]
    rows: dict[str, list[dict[str, float]]] = {"run": [], "run --out": []}
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeat):
            # Alternated, so a change in the machine's load falls on both alike.
            rows["run"].append(measure(base))
            out = Path(tmp) / f"out{i}"
            rows["run --out"].append(measure([*base, "--out", str(out)]))
    return {
        name: {
            "wall": statistics.median(r["wall"] for r in runs),
            "rss_mb": statistics.median(r["rss_mb"] for r in runs),
            "pss_mb": statistics.median(r["pss_mb"] for r in runs),
        }
        for name, runs in rows.items()
    }


def in_process(scenario: str | None, repeat: int) -> dict[str, float]:
    import monorail

    s = monorail.Scenario.default() if scenario is None else monorail.Scenario.from_toml(scenario)
    r = monorail.simulate(s)
    import xarray  # noqa: F401  (its import is not to_xarray's cost)

    t = time.perf_counter()
    r.to_xarray()
    first = time.perf_counter() - t
    xr_times, nc_times = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(repeat):
            t = time.perf_counter()
            r.to_xarray()
            xr_times.append(time.perf_counter() - t)
            t = time.perf_counter()
            r.to_netcdf(Path(tmp) / "r.nc")
            nc_times.append(time.perf_counter() - t)
        size = os.path.getsize(Path(tmp) / "r.nc")
    return {
        "channels": len(r.channels),
        "samples": len(r.t),
        "to_xarray_first": first,
        "to_xarray": statistics.median(xr_times),
        "to_netcdf": statistics.median(nc_times),
        "netcdf_mb": size / 1e6,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", help="scenario TOML (default: the embedded default)")
    p.add_argument("--repeat", type=int, default=3, help="repeats of each measurement (3)")
    args = p.parse_args()
    scenario = [] if args.scenario is None else [args.scenario]
    cmd = run_commands(scenario, args.repeat)
    api = in_process(args.scenario, args.repeat)
    plain, out = cmd["run"], cmd["run --out"]
    print(f"monorail outputs, {api['channels']} channels x {api['samples']} samples, ", end="")
    print(f"median of {args.repeat}, {os.cpu_count()} cores")
    for name, row in (("monorail run", plain), ("monorail run --out", out)):
        print(
            f"  {name:20s}  {row['wall']:6.2f} s  {row['rss_mb']:6.0f} MB peak RSS  "
            f"{row['pss_mb']:6.0f} MB peak PSS of the process tree"
        )
    print(
        f"  ratio --out / plain   {out['wall'] / plain['wall']:6.2f} x  "
        f"{out['rss_mb'] / plain['rss_mb']:6.2f} x"
    )
    print(
        f"  to_xarray()           {api['to_xarray']:6.3f} s  "
        f"(first call {api['to_xarray_first']:.3f} s)"
    )
    print(f"  to_netcdf()           {api['to_netcdf']:6.3f} s  ({api['netcdf_mb']:.1f} MB file)")


if __name__ == "__main__":
    main()
