"""The Python examples of README.md and docs/user-guide.md run, and print what they say.

Every fenced ``python`` block is run in a fresh namespace, in a temporary directory, with the
Agg backend for matplotlib. A block written as a doctest (``>>>`` prompts) must print exactly
its shown output (``...`` matches anything, as doctest's ELLIPSIS), so the figures the docs
quote cannot drift from the code; a block without prompts must run without error.
"""

from __future__ import annotations

import doctest
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ("README.md", "docs/user-guide.md")
FENCE = re.compile(r"^```python\n(.*?)^```", re.S | re.M)


def blocks() -> list[tuple[str, int, str]]:
    found = []
    for doc in DOCS:
        text = (ROOT / doc).read_text(encoding="utf-8")
        for m in FENCE.finditer(text):
            line = text.count("\n", 0, m.start()) + 2
            found.append((doc, line, m.group(1)))
    return found


def test_the_docs_have_python_examples() -> None:
    # Both files hold examples, and at least one of them checks printed output.
    assert {doc for doc, _, _ in blocks()} == set(DOCS)
    assert any(">>> " in code for _, _, code in blocks())


@pytest.mark.parametrize(("doc", "line", "code"), blocks(), ids=lambda v: str(v)[:30])
def test_python_example_runs(doc: str, line: int, code: str, tmp_path, monkeypatch) -> None:
    import matplotlib

    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(os.environ, "MPLBACKEND", "Agg")
    name = f"{doc}:{line}"
    if ">>> " in code:
        parser = doctest.DocTestParser()
        test = parser.get_doctest(code, {"__name__": "__docs__"}, name, doc, line)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
        out: list[str] = []
        runner.run(test, out=out.append)
        assert runner.failures == 0, "".join(out)
    else:
        exec(compile(code, name, "exec"), {"__name__": "__docs__"})  # noqa: S102
    import matplotlib.pyplot as plt

    plt.close("all")


def test_the_readme_run_excerpt_is_what_monorail_run_prints() -> None:
    # The README shows an excerpt of the main job's output (`monorail run`, no arguments):
    # every line it shows must be a line the command prints now, so its figures cannot drift.
    import subprocess
    import sys

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    m = re.search(r"for the default scenario \(excerpt\)\n\n```\n(.*?)^```", text, re.S | re.M)
    assert m is not None, "the README's run excerpt"
    shown = [line for line in m.group(1).splitlines() if line.strip() and line != "..."]
    assert len(shown) > 10
    p = subprocess.run(
        [sys.executable, "-m", "monorail", "run", "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
        check=True,
    )
    printed = set(p.stdout.splitlines())
    missing = [line for line in shown if line not in printed]
    assert not missing, "\n".join(missing)
