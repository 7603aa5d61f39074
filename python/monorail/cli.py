"""The ``monorail`` command.

Until the train model lands, the main job is the beam verification report:
``monorail`` (or ``monorail verify``) runs it and prints a table; ``--json`` prints JSON.
"""

from __future__ import annotations

import argparse
import json
import sys

from monorail import __version__

__all__ = ["main"]


def _verify(as_json: bool) -> int:
    from monorail.verification import beam_report

    rows = beam_report()
    if as_json:
        print(json.dumps([r.to_dict() for r in rows], indent=2))
    else:
        width = max(len(r.check) for r in rows)
        print(f"monorail {__version__}: track-beam verification against closed forms")
        print(f"{'check':<{width}}  {'reference':>13}  {'monorail':>13}  {'rel. error':>10}  ok")
        for r in rows:
            mark = "yes" if r.passed else "NO"
            print(
                f"{r.check:<{width}}  {r.reference:13.6e}  {r.computed:13.6e}  "
                f"{r.relative_error:10.2e}  {mark}"
            )
        failed = sum(not r.passed for r in rows)
        print(f"{len(rows) - failed} passed, {failed} failed")
    return 0 if all(r.passed for r in rows) else 1


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``monorail`` command; returns the exit code."""
    parser = argparse.ArgumentParser(
        prog="monorail", description="Straddle-type monorail / track-beam dynamics."
    )
    parser.add_argument("--version", action="version", version=f"monorail {__version__}")
    sub = parser.add_subparsers(dest="command")
    verify = sub.add_parser("verify", help="beam verification report (the default)")
    verify.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    try:
        return _verify(args.json)
    except ValueError as err:  # a user mistake: one clear line, exit code 2
        print(f"monorail: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
