"""A command's output files are one set: all new, or what the directory held before.

``run``, ``mc``, ``sweep`` and ``reproduce`` write their files to a hidden staging directory
inside ``--out`` and move them into place together. Ctrl-C (SIGINT) and SIGTERM at any moment,
during the run or while the files are written, a full disk or a path taken by a directory
leave ``--out`` exactly as it was (listing, contents and modes): no partial set, no mixed set
of new and old files, no temporary file, no staging directory, and a directory the command
created is gone. Checkpoints survive the interrupt and a rerun resumes from them.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import resource
import signal
import stat
import subprocess
import sys
import textwrap
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from monorail import _files, cli
from monorail._files import STAGING_PREFIX, StagedOutputs, atomic_write, deferred_signals

# One car on two spans, half a second: a run of well under a second after the imports.
SHORT = "[solver]\nt_end = 0.5\n[train]\ncars = 1\n[route]\nn_spans = 2\n"
# The same without irregularities for 600 s: minutes of run, to be interrupted in the middle.
LONG = (
    "[solver]\nt_end = 600\n[train]\ncars = 1\n[route]\nn_spans = 2\n"
    "[irregularity]\nenabled = false\n"
)
# A refused command: interpreter start and imports on a loaded machine, no run.
REFUSE_S = 30.0
UMASK = _files._UMASK

# The CLI with SIGINT and SIGTERM at their usual handlers (a shell that starts the tests in the
# background hands its children SIGINT ignored, and Python then installs no KeyboardInterrupt
# handler). With MONORAIL_TEST_SLOW_WRITES=s every output file, once complete, is followed by
# s seconds of pause: the test can signal the command between two of its files.
DRIVER = textwrap.dedent(
    """
    import os, signal, sys, time
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    import monorail._files, monorail.cli
    slow = float(os.environ.get("MONORAIL_TEST_SLOW_WRITES", "0"))
    if slow:
        original = monorail._files.atomic_write
        def atomic_write(path, write):
            done = original(path, write)
            time.sleep(slow)
            return done
        monorail._files.atomic_write = atomic_write
        monorail.cli.atomic_write = atomic_write
    print("ready", flush=True)
    sys.exit(monorail.cli.main(sys.argv[1:]))
    """
)

EXIT = {signal.SIGINT: (130, "interrupted"), signal.SIGTERM: (143, "terminated")}


def listing(root: Path) -> dict[str, tuple[object, ...]]:
    """Every entry under ``root`` (hidden ones too): its kind, mode and content hash."""
    found: dict[str, tuple[object, ...]] = {}
    for dirpath, dirs, files in os.walk(root):
        for name in dirs + files:
            p = Path(dirpath) / name
            st = p.lstat()
            rel = p.relative_to(root).as_posix()
            if stat.S_ISLNK(st.st_mode):
                found[rel] = ("link", os.readlink(p))
            elif stat.S_ISDIR(st.st_mode):
                found[rel] = ("dir", stat.S_IMODE(st.st_mode))
            elif stat.S_ISREG(st.st_mode):
                digest = hashlib.sha256(p.read_bytes()).hexdigest()
                found[rel] = ("file", stat.S_IMODE(st.st_mode), digest)
            else:
                found[rel] = ("other", stat.S_IFMT(st.st_mode))
    return found


def leftovers(root: Path) -> list[str]:
    """Temporary files and staging directories under ``root``."""
    return [
        rel
        for rel in listing(root)
        if rel.endswith(".tmp") or STAGING_PREFIX in rel or ".monorail-probe." in rel
    ]


def previous_set(out: Path, names: tuple[str, ...]) -> None:
    """Fill ``out`` with an earlier set of results (recognizable contents) and a user's file."""
    for name in names:
        p = out / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(f"previous {name}\n")
    (out / "notes.txt").write_text("the user's own file\n")


def staged_files(out: Path) -> list[Path]:
    return [p for d in out.glob(STAGING_PREFIX + "*") for p in d.rglob("*") if p.is_file()]


def wait_for(condition: object, proc: subprocess.Popen[str], what: str, limit: float = 120.0):
    """Poll ``condition()`` in a tight loop until it is true; fail if the command ends first."""
    deadline = time.monotonic() + limit
    while True:
        value = condition()  # type: ignore[operator]
        if value:
            return value
        if proc.poll() is not None:
            err = proc.stderr.read() if proc.stderr else ""
            pytest.fail(f"the command ended (code {proc.returncode}) before {what}: {err}")
        if time.monotonic() > deadline:
            pytest.fail(f"no {what} after {limit} s")
        time.sleep(0.001)


@contextlib.contextmanager
def command(args: list[str], slow: float = 0.0) -> Iterator[subprocess.Popen[str]]:
    env = {**os.environ, "MONORAIL_TEST_SLOW_WRITES": str(slow)}
    p = subprocess.Popen(
        [sys.executable, "-c", DRIVER, *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        start_new_session=True,
    )
    try:
        assert p.stdout is not None
        assert p.stdout.readline().strip() == "ready"
        yield p
    finally:
        if p.poll() is None:
            p.kill()
        p.wait()


def signal_at(args: list[str], out: Path, phase: str, sig: int, slow: float = 0.0) -> str:
    """Run the command, send ``sig`` in ``phase``; assert its exit; return its stderr.

    ``phase``: "work" (the staging directory is there, no output file yet: the run or the
    study is under way) or "writing" (the first output file has appeared in the staging
    directory).
    """
    with command(args, slow) as p:
        if phase == "work":
            wait_for(lambda: list(out.glob(STAGING_PREFIX + "*")), p, "a staging directory")
            time.sleep(0.3)
            assert p.poll() is None and not staged_files(out), "the work ended too soon"
        else:
            wait_for(lambda: staged_files(out), p, "a staged output file")
        p.send_signal(sig)
        p.wait(timeout=60)
        err = p.stderr.read() if p.stderr else ""
    code, word = EXIT[sig]
    assert p.returncode == code, err
    assert word in err and "Traceback" not in err, err
    return err


def scenario(tmp_path: Path, name: str, text: str) -> str:
    d = tmp_path / "scenarios"
    d.mkdir(exist_ok=True)
    (d / name).write_text(text)
    return str(d / name)


# --- signals: the previous state, exactly ------------------------------------------------


@pytest.mark.parametrize(
    ("phase", "slow", "sig", "force"),
    [
        ("work", 0.0, signal.SIGINT, False),
        ("work", 0.0, signal.SIGTERM, True),
        ("writing", 0.0, signal.SIGINT, True),
        ("writing", 0.0, signal.SIGTERM, False),
        ("writing", 0.5, signal.SIGINT, False),
        ("writing", 0.5, signal.SIGINT, True),
        ("writing", 0.5, signal.SIGTERM, False),
        ("writing", 0.5, signal.SIGTERM, True),
    ],
    ids=lambda v: getattr(v, "name", str(v)),
)
def test_a_signalled_run_leaves_the_previous_state(
    tmp_path: Path, phase: str, slow: float, sig: int, force: bool
) -> None:
    toml = scenario(tmp_path, "s.toml", LONG if phase == "work" else SHORT)
    area = tmp_path / "area"
    area.mkdir()
    out = area / "out"
    if force:
        out.mkdir()
        previous_set(out, cli._OUTPUTS)
    before = listing(area)
    args = ["run", toml, "--quiet", "--out", str(out), *(["--force"] if force else [])]
    signal_at(args, out, phase, sig, slow)
    assert listing(area) == before
    assert force or not out.exists()  # the directory it created is gone


@pytest.mark.parametrize(
    ("phase", "slow", "sig", "force"),
    [
        ("work", 0.0, signal.SIGTERM, True),
        ("writing", 0.5, signal.SIGINT, True),
        ("writing", 0.5, signal.SIGTERM, False),
    ],
    ids=lambda v: getattr(v, "name", str(v)),
)
def test_a_signalled_monte_carlo_leaves_the_previous_state(
    tmp_path: Path, phase: str, slow: float, sig: int, force: bool
) -> None:
    toml = scenario(tmp_path, "s.toml", SHORT)
    area = tmp_path / "area"
    area.mkdir()
    out = area / "mc"
    if force:
        out.mkdir()
        previous_set(out, cli._MC_OUTPUTS)
    before = listing(area)
    samples = "200" if phase == "work" else "2"
    args = ["mc", toml, "--samples", samples, "--workers", "1", "--quiet", "--out", str(out)]
    signal_at([*args, *(["--force"] if force else [])], out, phase, sig, slow)
    assert listing(area) == before
    assert force or not out.exists()


def test_an_interrupted_study_keeps_its_checkpoint_and_resumes(tmp_path: Path) -> None:
    toml = scenario(tmp_path, "s.toml", SHORT)
    out, ck = tmp_path / "mc", tmp_path / "ck"
    n = "24"
    args = ["mc", toml, "--samples", n, "--workers", "1", "--quiet", "--out", str(out)]
    with command([*args, "--checkpoint", str(ck)]) as p:
        wait_for(lambda: len(list(ck.glob("*/sample-*.json"))) >= 2, p, "two checkpointed samples")
        p.send_signal(signal.SIGINT)
        p.wait(timeout=60)
    assert p.returncode == 130
    assert not out.exists()  # no results, and the directory it created is gone
    kept = {f.name: f.read_bytes() for f in ck.glob("*/sample-*.json")}
    assert len(kept) >= 2 and not leftovers(ck)
    resumed = subprocess.run(
        [sys.executable, "-m", "monorail", *args, "--checkpoint", str(ck)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert resumed.returncode == 0, resumed.stderr
    assert {f.name: f.read_bytes() for f in ck.glob("*/sample-*.json") if f.name in kept} == kept
    assert len(list(ck.glob("*/sample-*.json"))) == int(n)
    straight = subprocess.run(
        [sys.executable, "-m", "monorail", *args[:-1], str(tmp_path / "straight")],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert straight.returncode == 0, straight.stderr
    for name in ("samples.csv", "summary.csv"):
        assert (out / name).read_text() == (tmp_path / "straight" / name).read_text(), name
    assert sorted(os.listdir(out)) == sorted(cli._MC_OUTPUTS)


# --- refused before the run ---------------------------------------------------------------


def test_a_result_path_taken_by_a_directory_or_a_link_is_refused_before_the_run(
    tmp_path: Path,
) -> None:
    toml = scenario(tmp_path, "s.toml", SHORT)
    area = tmp_path / "area"
    runs = area / "run"
    (runs / "result.nc").mkdir(parents=True)
    (runs / "result.nc" / "keep.txt").write_text("a directory of the user's")
    (runs / "indices.json").write_text("previous")
    mc = area / "mc"
    (mc / "samples.nc").mkdir(parents=True)
    fifo = area / "fifo"
    fifo.mkdir()
    os.mkfifo(fifo / "indices.json")
    rep = area / "rep"
    rep.mkdir()
    (area / "elsewhere").mkdir()
    (rep / "figures").symlink_to(area / "elsewhere")
    rep_file = area / "rep_file"
    rep_file.mkdir()
    (rep_file / "data").write_text("a file where a directory goes")
    cases = [
        (["run", toml, "--out", str(runs), "--force"], runs / "result.nc"),
        (["run", toml, "--out", str(runs)], runs / "result.nc"),
        (["mc", toml, "--samples", "1", "--out", str(mc), "--force"], mc / "samples.nc"),
        (["run", toml, "--out", str(fifo), "--force"], fifo / "indices.json"),
        (["reproduce", "--samples", "1", "--out", str(rep), "--force"], rep / "figures"),
        (["reproduce", "--samples", "1", "--out", str(rep_file)], rep_file / "data"),
    ]
    before = listing(area)
    t0 = time.monotonic()
    procs = [
        subprocess.Popen(
            [sys.executable, "-m", "monorail", *args, "--quiet"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for args, _ in cases
    ]
    for (args, path), p in zip(cases, procs, strict=True):
        stdout, err = p.communicate(timeout=300)
        assert time.monotonic() - t0 < REFUSE_S, args
        assert p.returncode == 2, (args, err)
        assert stdout == "", (args, stdout)  # refused before the run: no summary
        line = err.strip()
        assert "\n" not in line and line.startswith("monorail: error: --out: "), (args, err)
        assert str(path)[-50:] in line, (args, line)  # a long path is cut in the middle
    assert listing(area) == before


# --- a complete new set -------------------------------------------------------------------


def test_force_replaces_the_whole_set_and_keeps_other_files(tmp_path: Path) -> None:
    toml = scenario(tmp_path, "s.toml", SHORT)
    out = tmp_path / "out"
    out.mkdir()
    previous_set(out, cli._OUTPUTS)
    notes = (out / "notes.txt").read_bytes()
    p = subprocess.run(
        [sys.executable, "-m", "monorail", "run", toml, "--quiet", "--out", str(out), "--force"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert p.returncode == 0, p.stderr
    assert sorted(os.listdir(out)) == sorted([*cli._OUTPUTS, "notes.txt"])
    for name in cli._OUTPUTS:
        assert not (out / name).read_bytes().startswith(b"previous"), name  # all new
        assert stat.S_IMODE((out / name).stat().st_mode) == 0o666 & ~UMASK, name
    assert (out / "notes.txt").read_bytes() == notes
    assert not leftovers(tmp_path)


def test_a_full_disk_names_the_file_and_leaves_the_previous_state(tmp_path: Path) -> None:
    toml = scenario(tmp_path, "s.toml", SHORT)
    area = tmp_path / "area"
    area.mkdir()
    old = area / "old"
    old.mkdir()
    previous_set(old, cli._MC_OUTPUTS)
    before = listing(area)

    def small_files() -> None:  # the CSV files fit, samples.nc (about 30 kB) does not
        resource.setrlimit(resource.RLIMIT_FSIZE, (16_000, 16_000))

    for out, extra in ((area / "new" / "mc", []), (old, ["--force"])):
        p = subprocess.run(
            [sys.executable, "-m", "monorail", "mc", toml, "--samples", "2", "--quiet"]
            + ["--out", str(out), *extra],
            capture_output=True,
            text=True,
            timeout=600,
            preexec_fn=small_files,
        )
        assert p.returncode == 2, p.stderr
        line = p.stderr.strip()
        assert "\n" not in line and str(out / "samples.nc")[-50:] in line, line
        assert "File too large" in line, line
        assert listing(area) == before  # "new" (and "new/mc") removed again


# --- the staging directory, in-process ----------------------------------------------------


def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(path, lambda t: t.write_text(text))


def test_commit_removes_the_owned_files_the_new_set_lacks(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    for name in ("a.txt", "b.txt", "notes.txt"):
        (out / name).write_text(f"old {name}")
    staged = StagedOutputs(out, ("a.txt", "b.txt", "sub/c.txt"), force=True)
    _write(staged.dir / "a.txt", "new a")
    _write(staged.dir / "sub" / "c.txt", "new c")
    placed = staged.commit()
    assert sorted(placed) == [out / "a.txt", out / "sub" / "c.txt"]
    assert (out / "a.txt").read_text() == "new a"
    assert (out / "sub" / "c.txt").read_text() == "new c"
    assert not (out / "b.txt").exists()  # the previous set's, not in the new one
    assert (out / "notes.txt").read_text() == "old notes.txt"  # not the command's
    assert stat.S_IMODE((out / "a.txt").stat().st_mode) == 0o666 & ~UMASK
    assert not leftovers(tmp_path)


def test_a_failed_move_puts_the_previous_set_back(tmp_path: Path, monkeypatch) -> None:
    out = tmp_path / "out"
    out.mkdir()
    for name in ("a.txt", "b.txt", "c.txt"):
        (out / name).write_text(f"old {name}")
    before = listing(out)
    staged = StagedOutputs(out, ("a.txt", "b.txt", "c.txt", "d.txt"), force=True)
    for name in ("a.txt", "b.txt", "d.txt"):
        _write(staged.dir / name, f"new {name}")
    real = os.replace
    moves = []

    def failing(src: object, dst: object) -> None:
        if str(src).startswith(str(staged.dir)) and Path(dst).parent == out:
            moves.append(dst)
            if len(moves) == 2:
                raise OSError(28, "No space left on device")
        real(src, dst)  # type: ignore[arg-type]

    monkeypatch.setattr(_files.os, "replace", failing)
    with pytest.raises(OSError, match="No space"):
        staged.commit()
    monkeypatch.undo()
    assert listing(out) == before
    assert not leftovers(tmp_path)


def test_a_result_that_became_a_directory_during_the_run_is_not_replaced(tmp_path: Path) -> None:
    out = tmp_path / "out"
    staged = StagedOutputs(out, ("a.txt",), force=True)
    _write(staged.dir / "a.txt", "new")
    (out / "a.txt").mkdir()
    (out / "a.txt" / "keep").write_text("the user's")
    with pytest.raises(ValueError, match="a.txt is a directory"):
        staged.commit()
    assert (out / "a.txt" / "keep").read_text() == "the user's"
    assert not leftovers(tmp_path)


def test_discard_removes_the_staged_files_and_the_directories_it_created(tmp_path: Path) -> None:
    staged = StagedOutputs(tmp_path / "a" / "b" / "out", ("x.txt",), force=False)
    _write(staged.dir / "x.txt", "new")
    staged.discard()
    assert os.listdir(tmp_path) == []


def test_deferred_signals_hold_sigint_back_until_the_block_ends() -> None:
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        reached = False
        with pytest.raises(KeyboardInterrupt), deferred_signals():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)  # the handler would run here
            reached = True
        assert reached
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_signal_during_the_moves_puts_the_previous_set_back(tmp_path: Path, monkeypatch) -> None:
    out = tmp_path / "out"
    out.mkdir()
    for name in ("a.txt", "b.txt"):
        (out / name).write_text(f"old {name}")
    before = listing(out)
    staged = StagedOutputs(out, ("a.txt", "b.txt"), force=True)
    for name in ("a.txt", "b.txt"):
        _write(staged.dir / name, f"new {name}")
    real = os.replace

    def interrupted(src: object, dst: object) -> None:
        real(src, dst)  # type: ignore[arg-type]
        if Path(dst) == out / "a.txt":  # the first new file is in place: Ctrl-C
            os.kill(os.getpid(), signal.SIGINT)

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        monkeypatch.setattr(_files.os, "replace", interrupted)
        with pytest.raises(KeyboardInterrupt):
            staged.commit()
        monkeypatch.undo()
    finally:
        signal.signal(signal.SIGINT, previous)
    assert listing(out) == before
    assert not leftovers(tmp_path)


def test_reproduce_stages_its_subdirectories_and_force_drops_the_old_files(
    tmp_path: Path, monkeypatch
) -> None:
    from monorail import paper

    out = tmp_path / "rep"
    written: list[str] = list(paper.OUTPUTS)

    def fake(target: Path, **_: object) -> None:  # the studies' files, in no time
        for name in written:
            _write(Path(target) / name, f"new {name}")

    monkeypatch.setattr(paper, "reproduce", fake)
    assert cli.main(["reproduce", "--out", str(out), "--samples", "1", "--quiet"]) == 0
    assert sorted(listing(out)) == sorted([*paper.OUTPUTS, "figures", "data"])
    assert not leftovers(tmp_path)
    # Again with --force, the new set lacking a figure: no file of the old set stays.
    written = [n for n in paper.OUTPUTS if n != "figures/reproduction-grade.png"]
    assert cli.main(["reproduce", "--out", str(out), "--samples", "1", "--force"]) == 0
    assert not (out / "figures" / "reproduction-grade.png").exists()
    assert (out / "reproduction.md").read_text() == "new reproduction.md"
    assert not leftovers(tmp_path)
    # Interrupted: the second set stays as it was.
    before = listing(out)

    def interrupted(target: Path, **_: object) -> None:
        _write(Path(target) / "reproduction.md", "third")
        raise KeyboardInterrupt

    monkeypatch.setattr(paper, "reproduce", interrupted)
    assert cli.main(["reproduce", "--out", str(out), "--samples", "1", "--force"]) == 130
    assert listing(out) == before
