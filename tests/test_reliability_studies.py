"""Studies that cannot be corrupted: checkpoint files verified, ambiguous sweeps refused,
executors checked, output places refused or cleaned, every message cut and naming its field.

Each case is what a user (or a broken disk, a broken executor) could hand a study; none may
crash inside the package, be merged silently, or give a table other than a clean run's.
"""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import textwrap
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest

import monorail
from monorail import _files, cli, study
from monorail._files import STAGING_PREFIX

# One car on two spans, half a second: a sample in a fraction of a second.
TINY = monorail.Scenario.default().replace(
    train={"cars": 1},
    route={"n_spans": 2},
    alignment={"kind": "straight"},
    solver={"t_end": 0.5},
)
TINY_TOML = "[solver]\nt_end = 0.5\n[train]\ncars = 1\n[route]\nn_spans = 2\n"
N = 3
SEED = 7


def bits(frame: pd.DataFrame) -> np.ndarray:
    """The table's float64 bit patterns: equal means bitwise identical (NaN included)."""
    return np.ascontiguousarray(frame.to_numpy(dtype=np.float64)).view(np.uint64)


def run(checkpoint: Path | None = None, **options: Any) -> monorail.MonteCarloResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", study.CheckpointRecomputed)
        return monorail.monte_carlo(
            TINY, N, seed=SEED, workers=1, progress=False, checkpoint=checkpoint, **options
        )


@pytest.fixture(scope="module")
def clean() -> monorail.MonteCarloResult:
    return run()


@pytest.fixture(scope="module")
def stored(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A complete checkpoint of the study (copied by each test before it is damaged)."""
    root = tmp_path_factory.mktemp("stored")
    run(root)
    return root


def copy_of(stored: Path, tmp_path: Path) -> Path:
    root = tmp_path / "ck"
    shutil.copytree(stored, root)
    return root


def sample_file(root: Path, i: int) -> Path:
    (path,) = root.glob(f"*/sample-{i:07d}.json")
    return path


def resealed(record: dict[str, Any]) -> str:
    """A record changed on purpose with a valid checksum: its content must still be checked."""
    record["checksum"] = study._checksum(record)
    return json.dumps(record)


# --- 1. checkpoint records: parse, verify, schema ------------------------------------------

# (id, damage to the parsed record, or bytes/text written in its place)
EDITS: list[tuple[str, Any]] = [
    ("seed null", lambda d: {**d, "seed": None}),
    ("json list", lambda d: [d]),
    ("json number", lambda d: 3),
    ("json string", lambda d: "sample"),
    ("json null", lambda d: None),
    ("values one number", lambda d: {**d, "values": [123.0]}),
    ("values null without error", lambda d: {**d, "values": None}),
    ("values not numbers", lambda d: {**d, "values": ["x"] * len(d["values"])}),
    ("values a string", lambda d: {**d, "values": "1, 2, 3"}),
    ("values bools", lambda d: {**d, "values": [True] * len(d["values"])}),
    ("a value hand-edited", lambda d: {**d, "values": [123.0, *d["values"][1:]]}),
    (
        "a value nudged one ulp",
        lambda d: {**d, "values": [np.nextafter(d["values"][0], 1e300).item(), *d["values"][1:]]},
    ),  # noqa: E501
    ("values and an error", lambda d: {**d, "error": "diverged"}),
    ("error not a string", lambda d: {**d, "values": None, "error": 5}),
    ("field missing", lambda d: {k: v for k, v in d.items() if k != "channels"}),
    ("field unknown", lambda d: {**d, "extra": 1}),
    ("checksum missing", lambda d: {k: v for k, v in d.items() if k != "checksum"}),
    ("checksum not a string", lambda d: {**d, "checksum": 12}),
    ("checksum wrong", lambda d: {**d, "checksum": "0" * 64}),
    ("channels for a study without", lambda d: {**d, "channels": [[1.0, 2.0]]}),
    ("key of another study", lambda d: json.loads(resealed({**d, "key": "f" * 24}))),
    ("sample renumbered", lambda d: json.loads(resealed({**d, "sample": d["sample"] + 1}))),
    ("sample a string", lambda d: json.loads(resealed({**d, "sample": str(d["sample"])}))),
    ("seed changed", lambda d: json.loads(resealed({**d, "seed": d["seed"] + 1}))),
    ("seed a float", lambda d: json.loads(resealed({**d, "seed": float(d["seed"])}))),
    ("columns cut", lambda d: json.loads(resealed({**d, "columns": d["columns"][:3]}))),
    ("values cut", lambda d: json.loads(resealed({**d, "values": d["values"][:3]}))),
    ("values null sealed", lambda d: json.loads(resealed({**d, "values": None}))),
    ("values one sealed", lambda d: json.loads(resealed({**d, "values": [123.0]}))),
    (
        "values strings sealed",
        lambda d: json.loads(resealed({**d, "values": ["1"] * len(d["values"])})),
    ),  # noqa: E501
    (
        "failed with channels sealed",
        lambda d: json.loads(resealed({**d, "values": None, "error": "x", "channels": [[1.0]]})),
    ),  # noqa: E501
]
RAW: list[tuple[str, bytes]] = [
    ("empty file", b""),
    ("truncated", b'{"key": "'),
    ("not utf-8", b'{"key": "\xff\xfe"}'),
    ("binary zeros", b"\0" * 64),
    ("deeply nested", b"[" * 100_000 + b"]" * 100_000),
    ("json with NaN text", b"NaN"),
]


def assert_recomputed(root: Path, i: int, clean: monorail.MonteCarloResult) -> None:
    with pytest.warns(study.CheckpointRecomputed, match=f"sample {i}"):
        again = monorail.monte_carlo(TINY, N, seed=SEED, workers=1, progress=False, checkpoint=root)
    assert list(again.recomputed.index) == [i]
    assert again.recomputed[i].startswith(f"sample-{i:07d}.json ")
    assert np.array_equal(bits(again.indices), bits(clean.indices))
    assert again.failed.empty
    # The file was replaced by the new run's: the next study reads every file.
    third = run(root)
    assert third.recomputed.empty
    assert np.array_equal(bits(third.indices), bits(clean.indices))


@pytest.mark.parametrize(("name", "edit"), EDITS, ids=[e[0] for e in EDITS])
def test_a_damaged_record_is_recomputed_and_reported(name, edit, stored, tmp_path, clean):
    root = copy_of(stored, tmp_path)
    path = sample_file(root, 1)
    path.write_text(json.dumps(edit(json.loads(path.read_text()))))
    assert_recomputed(root, 1, clean)


@pytest.mark.parametrize(("name", "data"), RAW, ids=[r[0] for r in RAW])
def test_a_file_that_is_not_a_record_is_recomputed_and_reported(
    name, data, stored, tmp_path, clean
):
    root = copy_of(stored, tmp_path)
    sample_file(root, 2).write_bytes(data)
    assert_recomputed(root, 2, clean)


def test_a_record_reformatted_but_equal_is_read_not_recomputed(stored, tmp_path, clean):
    # Indentation and key order are not content: the checksum is over canonical JSON.
    root = copy_of(stored, tmp_path)
    path = sample_file(root, 0)
    d = json.loads(path.read_text())
    path.write_text(json.dumps(dict(reversed(list(d.items()))), indent=4))
    with warnings.catch_warnings():
        warnings.simplefilter("error", study.CheckpointRecomputed)
        again = monorail.monte_carlo(TINY, N, seed=SEED, progress=False, checkpoint=root)
    assert again.recomputed.empty
    assert np.array_equal(bits(again.indices), bits(clean.indices))


def test_a_failed_sample_record_round_trips_with_its_checksum(tmp_path, monkeypatch):
    # The stand-in batch fails odd samples: their records (values null, an error) verify.
    class Failing:
        def columns(self):
            return ["MCF.sperling_vertical"]

        def kept_sample_rate(self):
            return 100.0

        def run(self, seed, samples, threads, on_sample, stop=None):
            for i in samples:
                s = monorail.sample_seed(seed, i)
                if i % 2:
                    on_sample(i, s, None, "diverged", [])
                else:
                    on_sample(i, s, np.array([float(i)]), None, [])

    key = study._batch_key(TINY.to_json(), study._settings())
    monkeypatch.setitem(study._BATCH_CACHE, key, Failing())
    first = monorail.monte_carlo(TINY, 4, seed=1, progress=False, checkpoint=tmp_path)
    again = monorail.monte_carlo(TINY, 4, seed=1, progress=False, checkpoint=tmp_path)
    assert list(first.failed.index) == [1, 3] == list(again.failed.index)
    assert again.recomputed.empty
    # A failed record without its message is not a failed sample: recomputed.
    path = next(tmp_path.glob("*/sample-0000001.json"))
    d = json.loads(path.read_text())
    path.write_text(resealed({**d, "error": None}))
    with pytest.warns(study.CheckpointRecomputed):
        third = monorail.monte_carlo(TINY, 4, seed=1, progress=False, checkpoint=tmp_path)
    assert list(third.recomputed.index) == [1] and list(third.failed.index) == [1, 3]


def test_kept_channels_cut_in_a_record_are_recomputed(tmp_path):
    name = "MCF.car_body.acceleration.vertical"
    opts = {"channels": [name], "decimate": 10}
    first = run(tmp_path, **opts)
    path = sample_file(tmp_path, 0)
    d = json.loads(path.read_text())
    path.write_text(resealed({**d, "channels": []}))
    again = run(tmp_path, **opts)
    assert list(again.recomputed.index) == [0]
    assert np.array_equal(again.channels[name], first.channels[name])


def test_a_sample_path_taken_by_a_directory_is_refused_before_running(stored, tmp_path):
    root = copy_of(stored, tmp_path)
    path = sample_file(root, 1)
    path.unlink()
    path.mkdir()
    with pytest.raises(ValueError, match=r"checkpoint: .*sample-0000001.json must be a regular"):
        run(root)


def test_a_killed_writes_temporary_file_is_removed_when_stale(stored, tmp_path):
    root = copy_of(stored, tmp_path)
    d = sample_file(root, 0).parent
    old, new = d / ".sample-0000009.json.abc.tmp", d / ".sample-0000008.json.def.tmp"
    old.write_text("{")
    new.write_text("{")
    past = time.time() - 2 * study._STALE_TMP_S
    os.utime(old, (past, past))
    run(root)
    assert not old.exists() and new.exists()  # a fresh one may be another study's write


@pytest.mark.parametrize("value", ["", 5, b"", ["dir"]], ids=repr)
def test_a_checkpoint_that_is_not_a_path_is_refused(value):
    with pytest.raises(ValueError, match="checkpoint: must be a directory path"):
        monorail.monte_carlo(TINY, 1, progress=False, checkpoint=value)


def test_property_random_byte_damage_never_changes_the_resumed_table(stored, tmp_path, clean):
    # Random bytes of random files overwritten (a bad disk, a half-copied directory): what
    # is read must be exactly what was written (else recomputed), so the resumed table is
    # the clean run's bit for bit, every time.
    rng = random.Random(20261218)
    for trial in range(12):
        root = copy_of(stored, tmp_path / str(trial))
        files = sorted(root.glob("*/sample-*.json"))
        for path in rng.sample(files, rng.randint(1, len(files))):
            data = bytearray(path.read_bytes())
            for _ in range(rng.randint(1, 6)):
                data[rng.randrange(len(data))] = rng.randrange(256)
            if rng.random() < 0.2:
                data = data[: rng.randrange(len(data))]
            path.write_bytes(bytes(data))
        resumed = run(root)
        assert np.array_equal(bits(resumed.indices), bits(clean.indices)), trial
        assert [int(s) for s in resumed.seeds] == [int(s) for s in clean.seeds]
        assert resumed.failed.empty


# --- 2. sweeps: one value once, one field once ---------------------------------------------


def no_sample_runs(monkeypatch) -> None:
    def refuse(*args: Any, **kwargs: Any) -> None:
        raise AssertionError("a sample ran before the sweep was refused")

    monkeypatch.setattr(study, "_run_on", refuse)


@pytest.mark.parametrize(
    ("parameter", "values", "message"),
    [
        ("alignment.radius", [100, 100.0], "values: must not repeat a value for alignment.radius"),
        ("alignment.offset_d", [-0.0, 0.0], "must not repeat a value for alignment.offset_d"),
        ("alignment.radius", [np.float64(300), 300], "must not repeat"),
        ("alignment.radius", np.array([100.0, 200.0, 100.0]), "must not repeat"),
        ("train.cars", [1, True, 1.0], "got 1 and 1.0 (the same value)"),
        (["alignment.radius", "alignment.radius"], [[100], [200]], "parameter: must name two"),
        (
            ["alignment.slope_changes.0.grade_percent", "alignment.slope_changes.00.grade_percent"],
            [[1.0], [2.0]],
            "twice",
        ),
        (["alignment.elements", "alignment.elements.0.radius"], [[[]], [1]], "inside the other"),
        (["alignment.radius"], [[100]], "parameter: must be one field or a list of two"),
        ("alignment.radius", "100", "values: must be a list"),
    ],
    ids=lambda v: str(v)[:30],
)
def test_an_ambiguous_sweep_is_refused_before_any_sample(parameter, values, message, monkeypatch):
    no_sample_runs(monkeypatch)
    with pytest.raises(ValueError, match=message.replace("(", r"\(").replace(")", r"\)")):
        monorail.sweep(TINY, parameter, values, progress=False)


def test_minus_zero_and_numpy_values_are_normalized_in_the_index():
    base = TINY.replace(irregularity={"running": {"scale": 1.0}})
    t = monorail.sweep(base, "irregularity.running.scale", [np.float64(-0.0), 1.0], progress=False)
    levels = list(t.index.get_level_values(0))
    assert levels == [0.0, 1.0] and all(type(v) is float for v in levels)
    assert np.copysign(1.0, levels[0]) == 1.0  # +0.0, not -0.0
    assert t.index.is_unique


def test_a_case_that_fails_validation_cuts_its_value(monkeypatch):
    no_sample_runs(monkeypatch)
    with pytest.raises(ValueError) as err:
        monorail.sweep(TINY, "train.preset", ["x" * 100_000], progress=False)
    text = str(err.value)
    assert text.startswith("train.preset = 'xxx") and len(text) < 600, len(text)


def test_the_cli_refuses_a_repeated_sweep_value_before_running(tmp_path, capsys):
    out = tmp_path / "sw"
    code = cli.main(
        ["sweep", "default", "alignment.radius", "100", "100.0", "--quiet", "--out", str(out)]
    )
    err = capsys.readouterr().err
    assert code == 2 and "must not repeat a value for alignment.radius" in err, err
    assert not out.exists()


def test_the_cli_cuts_a_long_sweep_value(tmp_path, capsys):
    code = cli.main(["sweep", "default", "train.preset", "y" * 100_000, "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "train.preset" in err and len(err) < 600, len(err)


# --- 3. executors: checked by protocol, their chunks checked ---------------------------------


class Done:
    """A finished future holding ``value``."""

    def __init__(self, value: Any) -> None:
        self.value = value
        self.cancelled_ = False

    def done(self) -> bool:
        return True

    def result(self, timeout: float | None = None) -> Any:
        return self.value

    def cancel(self) -> bool:
        self.cancelled_ = True
        return False

    def cancelled(self) -> bool:
        return False


class Tampering:
    """Runs each chunk at once and returns it changed by ``tamper``."""

    def __init__(self, tamper: Any) -> None:
        self.tamper = tamper

    def submit(self, fn: Any, *args: Any) -> Done:
        return Done(self.tamper(fn(*args)))


def cut_columns(r):
    columns, outs, rate = r
    for s in outs:
        s.values = s.values[:5]
    return columns[:5], outs, rate


def drop_sample(r):
    return r[0], [], r[2]


def renumber(r):
    for s in r[1]:
        s.sample += 1
    return r


def reseed(r):
    for s in r[1]:
        s.seed += 1
    return r


def short_values(r):
    for s in r[1]:
        s.values = s.values[:-1]
    return r


def nan_row_without_error(r):
    for s in r[1]:
        s.values = None
    return r


def twice(r):
    return r[0], r[1] * 2, r[2]


@pytest.mark.parametrize(
    ("tamper", "message"),
    [
        (cut_columns, "with 5 columns, not the study's"),
        (drop_sample, "with 0 samples, not 1"),
        (twice, "with 2 samples, not 1"),
        (renumber, "with other samples than those sent"),
        (reseed, "holds the seed"),
        (short_values, "columns"),
        (nan_row_without_error, "no values and no error"),
        (lambda r: None, "not (columns, samples, rate)"),
        (lambda r: (r[0], [{"sample": 0}], r[2]), "something else than samples"),
        (lambda r: (r[0], r[1]), "not (columns, samples, rate)"),
    ],
    ids=lambda v: getattr(v, "__name__", str(v))[:30],
)
def test_a_chunk_not_as_sent_is_refused_naming_the_executor(tamper, message, tmp_path):
    with pytest.raises(ValueError, match=r"executor: the chunk of samples \[0\] came back") as e:
        monorail.monte_carlo(
            TINY, 2, executor=Tampering(tamper), progress=False, checkpoint=tmp_path
        )
    assert message in str(e.value)
    # nothing of a refused chunk reached the checkpoint
    assert not list(tmp_path.glob("*/sample-*.json"))


def test_an_honest_executor_gives_the_threaded_table(clean):
    r = monorail.monte_carlo(TINY, N, seed=SEED, executor=Tampering(lambda r: r), progress=False)
    assert np.array_equal(bits(r.indices), bits(clean.indices))


class NoDone:
    def result(self):
        return None


@pytest.mark.parametrize(
    ("executor", "message"),
    [
        (object(), "executor: must have submit(fn, *args)"),
        ("pool", "executor: must have submit"),
        (type("S", (), {"submit": 5})(), "executor: must have submit"),
        (type("S", (), {"submit": lambda self, fn, *a: 5})(), "must return a future with done()"),
        (type("S", (), {"submit": lambda self, fn, *a: NoDone()})(), "future with done()"),
        (type("S", (), {"submit": lambda self: None})(), "executor: submit(fn, *args) failed"),
    ],
    ids=["object", "string", "submit not callable", "returns int", "no done", "bad signature"],
)
def test_a_wrong_executor_is_refused_naming_it(executor, message):
    for call in (
        lambda: monorail.monte_carlo(TINY, 2, executor=executor, progress=False),
        lambda: monorail.sweep(TINY, "train.speed_kmh", [30.0], executor=executor, progress=False),
    ):
        with pytest.raises(ValueError) as err:
            call()
        assert message in str(err.value)


def test_a_shut_down_pool_is_refused_naming_the_executor():
    from concurrent.futures import ThreadPoolExecutor

    pool = ThreadPoolExecutor(1)
    pool.shutdown()
    with pytest.raises(ValueError, match=r"executor: submit\(fn, \*args\) failed \(RuntimeError"):
        monorail.monte_carlo(TINY, 1, executor=pool, progress=False)


class Never:
    """A future that never finishes (a lost worker); records that it was cancelled."""

    def __init__(self) -> None:
        self.cancels = 0

    def done(self) -> bool:
        return False

    def result(self, timeout: float | None = None) -> Any:
        time.sleep(timeout if timeout is not None else 3600)
        raise TimeoutError

    def cancel(self) -> bool:
        self.cancels += 1
        return False

    def cancelled(self) -> bool:
        return False


class _InterruptingStudy:
    def on_chunk(self, chunk, result):
        raise KeyboardInterrupt


def test_an_interrupt_cancels_pending_futures_and_returns_within_two_seconds():
    # The first chunk's hand-over is interrupted; five futures never finish (lost workers):
    # each is cancelled once and the study does not wait for them.
    stuck = [Never() for _ in range(5)]
    timer = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        study._wait_all(
            [(Done(None), _InterruptingStudy(), [0])]
            + [(f, None, [i]) for i, f in enumerate(stuck, start=1)]
        )
    assert time.monotonic() - timer < 2.0
    assert [f.cancels for f in stuck] == [1] * 5


def test_ctrl_c_in_a_study_on_a_stuck_executor_returns_within_two_seconds(tmp_path):
    futures: list[Any] = []

    class HalfStuck:
        """The first chunk runs; every other never finishes."""

        def submit(self, fn, *args):
            futures.append(Done(fn(*args)) if not futures else Never())
            return futures[-1]

    def interrupt(done: int, total: int) -> None:
        raise KeyboardInterrupt

    timer = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        monorail.monte_carlo(TINY, 6, executor=HalfStuck(), progress=interrupt, checkpoint=tmp_path)
    assert time.monotonic() - timer < 2.0 + 1.0  # + the one sample run in submit
    assert all(f.cancels == 1 for f in futures[1:])
    assert len(list(tmp_path.glob("*/sample-*.json"))) == 1  # the finished chunk is kept


@pytest.mark.parametrize("progress", ["yes", 1, None, 0.5, [True]], ids=repr)
def test_a_mistyped_progress_is_refused(progress, monkeypatch):
    no_sample_runs(monkeypatch)
    with pytest.raises(ValueError, match="progress: must be True, False or a callable"):
        monorail.monte_carlo(TINY, 1, progress=progress)
    with pytest.raises(ValueError, match="progress: must be True, False or a callable"):
        monorail.sweep(TINY, "train.speed_kmh", [30.0], progress=progress)


def test_a_numpy_bool_progress_is_a_bool():
    r = monorail.monte_carlo(TINY, 1, progress=np.False_)
    assert len(r.indices) == 1


def test_columns_are_known_before_any_sample_of_a_study():
    # A study whose every sample fails still has the model's columns (rows of NaN).
    batch = study._batch(TINY.to_json(), study._settings())
    columns = batch.columns()
    assert columns == list(run().indices.columns)
    assert "MCF.sperling_vertical" in columns and "span2.fully_crossed" in columns


# --- 4. output places ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["mc", "--samples", "1", "--quiet", "--out", ""], "--out"),
        (["sweep", "default", "train.speed_kmh", "30", "--quiet", "--out", ""], "--out"),
        (["reproduce", "--samples", "1", "--quiet", "--out", ""], "--out"),
        (["run", "--quiet", "--out", ""], "--out"),
        (["mc", "--samples", "1", "--quiet", "--checkpoint", ""], "--checkpoint"),
        (["sweep", "default", "train.speed_kmh", "30", "--checkpoint", ""], "--checkpoint"),
    ],
    ids=lambda v: " ".join(v)[:40] if isinstance(v, list) else v,
)
def test_an_empty_path_is_refused_naming_the_flag(argv, flag, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(study, "_run_on", lambda *a, **k: pytest.fail("ran"))
    code = cli.main(argv)
    err = capsys.readouterr().err
    assert code == 2 and f"{flag}: must be a directory path, got ''" in err, err
    assert list(tmp_path.iterdir()) == []  # nothing written to the current directory


def dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def staging_name(pid: int, host: str | None = None, created: int | None = None) -> str:
    created = int(time.time()) - 5 if created is None else created
    return f"{STAGING_PREFIX}{host or _files._host()}.{pid}.{created}.abc_12"


def test_stale_staging_of_a_dead_process_is_removed_with_a_line(tmp_path, capsys):
    toml = tmp_path / "s.toml"
    toml.write_text(TINY_TOML)
    out = tmp_path / "out"
    out.mkdir()
    dead = out / staging_name(dead_pid())
    (dead / "figures").mkdir(parents=True)
    (dead / "figures" / "x.png").write_text("half")
    alive = out / staging_name(os.getpid())
    alive.mkdir()
    foreign = out / staging_name(dead_pid(), host="00000000")
    foreign.mkdir()
    old_style = out / f"{STAGING_PREFIX}k2j3h4"
    old_style.mkdir()
    code = cli.main(["mc", str(toml), "--samples", "1", "--quiet", "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    assert not dead.exists()
    assert "the staging directory of process" in err and dead.name[-20:] in err, err
    assert alive.exists() and foreign.exists() and old_style.exists()
    assert (out / "samples.csv").is_file()


def test_a_reused_pid_does_not_keep_a_stale_staging_directory(tmp_path):
    # The pid is alive (this process's parent) but started long after the directory.
    if not Path(f"/proc/{os.getppid()}").exists():
        pytest.skip("no /proc")
    d = tmp_path / staging_name(os.getppid(), created=1_000_000)
    d.mkdir()
    removed = _files.remove_stale_staging(tmp_path)
    assert removed == [(d, os.getppid())] and not d.exists()


def test_a_staging_directory_records_its_owner_and_age(tmp_path):
    staged = _files.StagedOutputs(tmp_path / "out", ["a.txt"], False)
    try:
        host, pid, created, _ = staged.dir.name[len(STAGING_PREFIX) :].split(".")
        assert host == _files._host() and int(pid) == os.getpid()
        assert abs(int(created) - time.time()) < 60
        assert _files.remove_stale_staging(tmp_path / "out") == []  # its owner runs
    finally:
        staged.discard()


def test_a_message_naming_a_staged_temporary_file_names_the_result(tmp_path):
    staged = _files.StagedOutputs(tmp_path / "out", ["data/a.csv"], False)
    try:
        text = f"cannot write '{staged.dir}/data/.a.csv.x7_k2.tmp' (disk full)"
        want = f"cannot write '{tmp_path / 'out'}/data/a.csv' (disk full)"
        assert cli._unstaged(text, staged) == want
    finally:
        staged.discard()


INTERRUPTED = textwrap.dedent(
    """
    import signal, sys
    signal.signal(signal.SIGINT, signal.default_int_handler)
    import monorail.cli
    print("ready", flush=True)
    sys.exit(monorail.cli.main(sys.argv[1:]))
    """
)


def test_an_interrupted_reproduce_exits_within_two_seconds(tmp_path):
    out = tmp_path / "rep"
    p = subprocess.Popen(
        [sys.executable, "-c", INTERRUPTED, "reproduce", "--samples", "2", "--quiet",
         "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
    )  # fmt: skip
    try:
        assert p.stdout is not None and p.stdout.readline().strip() == "ready"
        deadline = time.monotonic() + 120
        while not list(out.glob(STAGING_PREFIX + "*")):
            assert p.poll() is None and time.monotonic() < deadline
            time.sleep(0.01)
        time.sleep(3.0)  # in the middle of the sweeps
        assert p.poll() is None
        p.send_signal(signal.SIGINT)
        sent = time.monotonic()
        p.wait(timeout=30)
        took = time.monotonic() - sent
    finally:
        if p.poll() is None:
            p.kill()
        p.wait()
    err = p.stderr.read() if p.stderr else ""
    assert p.returncode == 130 and "interrupted" in err, err
    assert took < 2.0, took
    assert not out.exists()


def test_the_cli_reports_recomputed_samples_in_a_line(tmp_path, capsys):
    toml = tmp_path / "s.toml"
    toml.write_text(TINY_TOML)
    ck = tmp_path / "ck"
    argv = ["mc", str(toml), "--samples", "2", "--quiet", "--checkpoint", str(ck)]
    assert cli.main(argv) == 0
    capsys.readouterr()
    next(ck.glob("*/sample-0000001.json")).write_text('{"seed": null}')
    assert cli.main(argv) == 0
    err = capsys.readouterr().err
    assert "monorail: checkpoint: 1 sample(s) run again" in err and "sample 1" in err, err
    assert "Traceback" not in err and "UserWarning" not in err


def test_a_sweep_lists_its_recomputed_samples(tmp_path):
    opts = {"n_samples": 2, "progress": False, "checkpoint": tmp_path}
    monorail.sweep(TINY, "train.speed_kmh", [30.0, 40.0], **opts)
    damaged = sorted(tmp_path.glob("*/sample-0000000.json"))[0]
    damaged.write_text("[]")
    with pytest.warns(study.CheckpointRecomputed):
        t = monorail.sweep(TINY, "train.speed_kmh", [30.0, 40.0], **opts)
    (case,) = t.attrs["recomputed"]
    assert case[1] == 0 and "holds a JSON list" in case[2]
    assert t.index.is_unique


# --- 5. messages: cut, naming the field, fitting its range -----------------------------------


@pytest.mark.parametrize(
    ("table", "field", "allowed"),
    [
        ({"solver": {"dt": 1e-310}}, "solver.dt", "must be >= 1e-7 (s)"),
        ({"irregularity": {"guide": {"scale": 1e-310}}}, "irregularity.guide.scale", "0 or of"),
        ({"train": {"speed_kmh": 5e-324}}, "train.speed_kmh", "must be >= 0.1 (km/h)"),
        ({"route": {"span_length": -1e-310}}, "route.span_length", "must be"),
    ],
    ids=lambda v: str(v)[:30],
)
def test_a_subnormal_is_refused_in_the_fields_range(table, field, allowed):
    with pytest.raises(ValueError) as err:
        monorail.Scenario(table)
    text = str(err.value)
    assert text.startswith(f"{field}: ") and allowed in text, text
    if "0 or of" not in allowed:
        assert "0 or of magnitude" not in text, text


@pytest.mark.parametrize("field", ["route.n_spans", "route.n_modes", "irregularity.harmonics"])
def test_a_nan_in_an_integer_field_names_the_field(field):
    section, name = field.split(".")
    with pytest.raises(ValueError) as err:
        monorail.Scenario({section: {name: float("nan")}})
    assert str(err.value).startswith(f"{field}: "), str(err.value)


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("[irregularity]\nharmonics = nan\n", "irregularity.harmonics"),
        ("[irregularity]\nseed = inf\n", "irregularity.seed"),
        ("[route]\nn_modes = -inf\n", "route.n_modes"),
        ("[train]\ncars = nan\n", "train.cars"),
    ],
)
def test_a_nan_in_an_integer_field_of_a_toml_file_names_the_field(text, field, tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(ValueError) as err:
        monorail.Scenario.from_toml(path)
    assert str(err.value).startswith(f"{field}: must be a finite number"), str(err.value)


def test_long_values_are_cut_in_study_messages():
    long = "z" * 100_000
    for call in (
        lambda: monorail.monte_carlo(TINY, 1, progress=long),
        lambda: monorail.monte_carlo(TINY, 1, executor=long),
        lambda: monorail.monte_carlo(TINY, 1, checkpoint=[long]),
        lambda: monorail.sweep(TINY, long, [1]),
        lambda: monorail.sweep(TINY, "train.speed_kmh", [1], **{long: 1}),
        lambda: monorail.sweep(TINY, [long, "train.cars"], [[1], [1]]),
        lambda: monorail.monte_carlo(TINY, 1, method=long),
        lambda: monorail.monte_carlo(TINY, 1, seed=10**5000),
        lambda: monorail.monte_carlo(TINY, 10**5000),
        lambda: monorail.sweep(TINY, "train.speed_kmh", [10**5000]),
        lambda: monorail.sweep(TINY, "alignment.slope_changes." + "9" * 5000 + ".x", [1]),
    ):
        with pytest.raises(ValueError) as err:
            call()
        text = str(err.value)
        assert len(text) < 400 and ": " in text, text[:200]
        assert "Exceeds the limit" not in text or text.startswith("train.speed_kmh = "), text
