"""Monte Carlo studies over irregularity realizations, and parameter sweeps.

A study runs one scenario many times, each *sample* with its own irregularities, and keeps
the scalar indices of every sample (:meth:`monorail.Result.indices`, flattened to columns such
as ``"MCF.sperling_vertical"``). Sample ``i`` of a study seeded ``seed`` runs with
``irregularity.seed = sample_seed(seed, i)``, a function of the two numbers alone, so a study
gives bitwise the same table on any number of threads, on any executor and in any order, and
:meth:`MonteCarloResult.scenario` rebuilds any one sample for a full run.

- :func:`monte_carlo`: one scenario, ``n_samples`` samples, on the core's thread pool or an
  executor (``concurrent.futures.ProcessPoolExecutor``, a Dask ``distributed.Client``), with
  an optional checkpoint directory that makes an interrupted study resumable (every record
  checksummed and checked field by field: a file that does not verify is run again, never
  merged);
- :func:`monorail.sweeps.sweep` (its own module): the same over the values of one scenario
  field, or a grid of two.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import math
import os
import stat
import sys
import threading
import time
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from monorail import _checks, _native, evaluation
from monorail._checks import echo
from monorail._files import atomic_write, shown
from monorail.scenario import Scenario

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = ["CheckpointRecomputed", "MonteCarloResult", "monte_carlo", "sample_seed"]

FloatArray = npt.NDArray[np.float64]

#: Most samples of one study (a sample is a whole run; a million is weeks of machine time).
MAX_SAMPLES = 1_000_000
#: Checkpoint file layout version: a change makes old checkpoints unreadable, never misread.
_CHECKPOINT_FORMAT = 2


def sample_seed(seed: int, sample: int) -> int:
    """Return the irregularity seed of sample ``sample`` of a study seeded ``seed``."""
    return int(_native.sample_seed(_seed(seed), _count(sample, "sample", 0, MAX_SAMPLES - 1)))


def _count(value: Any, name: str, low: int, high: int) -> int:
    return _checks.integer(value, name, low, high)


def _seed(seed: Any) -> int:
    return _count(seed, "seed", 0, 2**63 - 1)


@dataclass(frozen=True)
class _Settings:
    """How each sample is reduced: the arguments of :meth:`monorail.Result.indices`."""

    segment: float = 5.0
    band: tuple[float, float] = (0.5, 40.0)
    method: str = "fft"
    lowpass_hz: float | None = None
    #: Channels kept from every sample, and the decimation factor applied to them.
    channels: tuple[str, ...] = ()
    decimate: int = 1

    def native(self) -> dict[str, Any]:
        return {
            "segment": self.segment,
            "band": self.band,
            "method": self.method,
            "lowpass": self.lowpass_hz,
            "channels": list(self.channels),
            "every": self.decimate,
        }


# ------------------------------------------------------------------------- running samples

#: One Batch per worker process or thread pool, for the study it last ran: chunks of one
#: study reuse the built model instead of building it again per chunk.
_BATCH_CACHE: dict[str, Any] = {}
_BATCH_LOCK = threading.Lock()


def _batch_key(scenario_json: str, settings: _Settings) -> str:
    return hashlib.sha256(f"{scenario_json}|{settings}".encode()).hexdigest()


def _batch(scenario_json: str, settings: _Settings) -> Any:
    key = _batch_key(scenario_json, settings)
    with _BATCH_LOCK:
        batch = _BATCH_CACHE.get(key)
        if batch is None:
            batch = _native.Batch(scenario_json, **settings.native())
            if len(_BATCH_CACHE) >= 4:
                _BATCH_CACHE.pop(next(iter(_BATCH_CACHE)))
            _BATCH_CACHE[key] = batch
    return batch


def _make_sample(sample: int, seed: int, values: Any, error: str | None, channels: Any) -> _Sample:
    """Return a sample from the core's outcome (NumPy arrays to plain lists)."""
    kept = [c.tolist() for c in channels] if values is not None and len(channels) else None
    return _Sample(sample, seed, None if values is None else values.tolist(), error, kept)


@dataclass
class _Sample:
    """One finished sample, as stored in a checkpoint."""

    sample: int
    seed: int
    values: list[float] | None
    error: str | None
    channels: list[list[float]] | None = None


def _run_chunk(
    scenario_json: str,
    settings: _Settings,
    seed: int,
    samples: list[int],
    threads: int = 1,
    stop: threading.Event | None = None,
) -> tuple[list[str] | None, list[_Sample], float]:
    """Run some samples of a study where this is called (worker process, Dask worker, thread).

    Picklable in, picklable out: this is what executors are sent. ``stop`` (thread executors
    only: signals reach the main thread alone) stops the chunk within 0.1 s once set.
    """
    return _run_batch(_batch(scenario_json, settings), seed, samples, threads, stop)


def _run_batch(
    batch: Any, seed: int, samples: list[int], threads: int, stop: threading.Event | None
) -> tuple[list[str] | None, list[_Sample], float]:
    """Run some samples on a built model.

    A thread executor's chunk is given the study's own: a model built again in a thread
    could not be stopped by ``stop``.
    """
    out: list[_Sample] = []

    def keep(sample: int, s: int, values: Any, error: str | None, channels: Any) -> None:
        out.append(_make_sample(sample, s, values, error, channels))

    batch.run(seed, samples, threads, keep, stop)
    return batch.columns(), out, batch.kept_sample_rate()


# ------------------------------------------------------------------------------ checkpoint

#: The fields of a checkpoint record, each checked on reading.
_RECORD_FIELDS = ("key", "sample", "seed", "columns", "values", "error", "channels", "checksum")
#: A temporary file of a checkpoint older than this (s) belongs to no running study (a write
#: takes milliseconds): it was left by a killed process and is removed.
_STALE_TMP_S = 3600.0


def _checksum(record: dict[str, Any]) -> str:
    """Return the SHA-256 of a record without its checksum, as canonical JSON.

    Floats are written as Python's shortest round-trip repr, so a record read back and
    written again gives the same text: the checksum verifies the numbers bit for bit.
    """
    body = {k: v for k, v in record.items() if k != "checksum"}
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


def _is_int(x: Any) -> bool:
    return isinstance(x, int) and not isinstance(x, bool)


def _floats(x: Any, n: int | None = None) -> bool:
    """Return whether ``x`` is a list of numbers (``n`` of them if given); NaN is one."""
    return (
        isinstance(x, list)
        and (n is None or len(x) == n)
        and all(isinstance(v, float) or _is_int(v) for v in x)
    )


def _sample_problem(
    s: Any, sample: int, seed: int, columns: list[str], n_channels: int
) -> str | None:
    """Return what is wrong with a finished sample of a study (None when it is sound).

    What a checkpoint record and an executor's chunk must both hold: the sample asked for,
    its seed, one value per column (or none, with the failure's message) and the kept
    channels, one series each, of one length.
    """
    if not isinstance(s, _Sample):
        return f"holds a {type(s).__name__} where a sample goes"
    if not _is_int(s.sample) or s.sample != sample:
        return f"holds sample {echo(s.sample)} where sample {sample} goes"
    if not _is_int(s.seed) or s.seed != sample_seed(seed, sample):
        return f"holds the seed {echo(s.seed)}, not the sample's {sample_seed(seed, sample)}"
    if s.values is None:
        if not isinstance(s.error, str):
            return f"has no values and no error message (error {echo(s.error)})"
        if s.channels is not None:
            return "has kept channels for a failed sample"
        return None
    if s.error is not None:
        return f"has values and an error ({echo(s.error)})"
    if not _floats(s.values, len(columns)):
        got = len(s.values) if isinstance(s.values, list) else echo(s.values)
        return f"has values {got} where the study has {len(columns)} columns"
    if n_channels == 0:
        return None if s.channels is None else "has kept channels the study did not ask for"
    if not (isinstance(s.channels, list) and len(s.channels) == n_channels):
        return f"must have {n_channels} kept channels"
    if not all(_floats(c) for c in s.channels) or len({len(c) for c in s.channels}) != 1:
        return "has kept channels that are not series of numbers of one length"
    return None


def _record_problem(d: Any, key: str, columns: list[str]) -> str | None:
    """Return what is wrong with the form of a parsed record (None when it is sound)."""
    if not isinstance(d, dict):
        return f"holds a JSON {type(d).__name__}, not a record"
    if set(d) != set(_RECORD_FIELDS):
        missing = sorted(set(_RECORD_FIELDS) - set(d))
        extra = sorted(set(d) - set(_RECORD_FIELDS))
        return f"has the fields missing {missing} and unknown {echo(extra)}"
    if not isinstance(d["checksum"], str) or d["checksum"] != _checksum(d):
        return "does not match its checksum"
    if d["key"] != key:
        return "belongs to another study (its key differs)"
    if d["columns"] != columns:
        return "has other columns than the study's"
    return None


class _Checkpoint:
    """Finished samples of one study on disk, one file each, written atomically.

    The study's key hashes the scenario, the seed, the index settings, the package version
    and the file format; samples live in ``DIR/<key>/sample-<i>.json``. Each record repeats
    the key, its sample number, its seed and the study's columns, and carries a SHA-256
    checksum of all of them and its values: a file that does not parse, does not verify or
    does not hold what the study expects is never merged; its sample is run again and
    reported (:attr:`MonteCarloResult.recomputed`).
    """

    def __init__(
        self,
        root: Path,
        scenario: Scenario,
        seed: int,
        settings: _Settings,
        columns: list[str],
    ) -> None:
        from monorail import __version__

        identity = {
            "format": _CHECKPOINT_FORMAT,
            "version": __version__,
            "scenario": json.loads(scenario.to_json()),
            "seed": seed,
            "settings": settings.native(),
        }
        text = json.dumps(identity, sort_keys=True)
        self.key = hashlib.sha256(text.encode()).hexdigest()[:24]
        self.seed, self.columns, self.n_channels = seed, columns, len(settings.channels)
        self.dir = Path(root) / self.key
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
            if not self.dir.is_dir():
                raise NotADirectoryError(errno.ENOTDIR, "not a directory")
        except OSError as err:
            raise ValueError(
                f"checkpoint: cannot create {shown(self.dir)} ({err.strerror})"
            ) from None
        self._remove_stale_temporaries()
        study = self.dir / "study.json"
        if not study.is_file():
            atomic_write(study, lambda tmp: tmp.write_text(text, encoding="utf-8"))

    def _remove_stale_temporaries(self) -> None:
        now = time.time()
        for tmp in self.dir.glob(".*.tmp"):
            with contextlib.suppress(OSError):
                if now - tmp.lstat().st_mtime > _STALE_TMP_S:
                    tmp.unlink()

    def _path(self, sample: int) -> Path:
        return self.dir / f"sample-{sample:07d}.json"

    def load(self, samples: Sequence[int]) -> tuple[dict[int, _Sample], dict[int, str]]:
        """Return the samples on disk that verify, and why each other file was not read."""
        done: dict[int, _Sample] = {}
        bad: dict[int, str] = {}
        for i in samples:
            path = self._path(i)
            try:
                st = os.lstat(path)
            except FileNotFoundError:
                continue  # not run yet (atomic writes leave no partial file)
            except OSError as err:
                reason = err.strerror
                raise ValueError(f"checkpoint: cannot read {shown(path)} ({reason})") from None
            if stat.S_ISLNK(st.st_mode):
                bad[i] = f"{path.name} is a symbolic link"  # replaced, never followed
                continue
            if not stat.S_ISREG(st.st_mode):
                raise ValueError(f"checkpoint: {shown(path)} must be a regular file")
            s, problem = self._read(path, i)
            if s is None:
                bad[i] = f"{path.name} {problem}"
            else:
                done[i] = s
        return done, bad

    def _read(self, path: Path, i: int) -> tuple[_Sample | None, str | None]:
        try:
            d = json.loads(path.read_bytes().decode("utf-8"))
            problem = _record_problem(d, self.key, self.columns)
        except OSError as err:
            return None, f"cannot be read ({err.strerror})"
        except (ValueError, RecursionError):  # not UTF-8, not JSON, nested beyond reason
            return None, "is not a JSON record"
        if problem is not None:
            return None, problem
        if d["sample"] != i:
            return None, f"holds sample {echo(d['sample'])}"
        s = _Sample(i, d["seed"], d["values"], d["error"], d["channels"])
        problem = _sample_problem(s, i, self.seed, self.columns, self.n_channels)
        if problem is not None:
            return None, problem
        s.values = None if s.values is None else [float(v) for v in s.values]
        return s, None

    def store(self, s: _Sample) -> None:
        record = {"key": self.key, "columns": self.columns, **s.__dict__}
        record["checksum"] = _checksum(record)
        text = json.dumps(record)
        atomic_write(self._path(s.sample), lambda tmp: tmp.write_text(text, encoding="utf-8"))


# -------------------------------------------------------------------------------- progress


class _Progress:
    """A one-line progress bar on a terminal: samples done, rate and ETA."""

    def __init__(self, total: int, enabled: bool | Callable[[int, int], object], label: str):
        self.total, self.label = total, label
        self.callback = enabled if callable(enabled) else None
        self.bar = enabled is True and sys.stderr.isatty()
        self.start = time.perf_counter()
        self.done = 0
        self.last = 0.0

    def advance(self, n: int = 1) -> None:
        self.done += n
        if self.callback is not None:
            self.callback(self.done, self.total)
        now = time.perf_counter()
        if self.bar and (now - self.last > 0.2 or self.done == self.total):
            self.last = now
            elapsed = now - self.start
            rate = self.done / elapsed if elapsed > 0 else 0.0
            eta = (self.total - self.done) / rate if rate > 0 else math.inf
            width = 30
            filled = int(width * self.done / max(self.total, 1))
            line = (
                f"\r{self.label} [{'#' * filled}{'.' * (width - filled)}] "
                f"{self.done}/{self.total}  {rate:.2f}/s  ETA {_duration(eta)}"
            )
            sys.stderr.write(line)
            if self.done == self.total:
                sys.stderr.write("\n")
            sys.stderr.flush()


def _duration(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "--"
    m, s = divmod(int(seconds + 0.5), 60)
    h, m = divmod(m, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


# --------------------------------------------------------------------------------- results


def _statistics(data: Any) -> dict[str, Any]:
    """Return mean, std (ddof = 1), p5, p50, p95 and count of a DataFrame or a groupby.

    Percentiles interpolate linearly between order statistics (NumPy's default); NaN (a
    failed sample) is left out of each.
    """
    return {
        "mean": data.mean(),
        "std": data.std(ddof=1),
        "p5": data.quantile(0.05),
        "p50": data.quantile(0.5),
        "p95": data.quantile(0.95),
        "count": data.count(),
    }


def _empty_series(name: str) -> pandas.Series:
    import pandas as pd

    return pd.Series(dtype=object, name=name).rename_axis("sample")


@dataclass
class MonteCarloResult:
    """The samples of one study.

    Attributes
    ----------
    indices : pandas.DataFrame
        One row per sample (index ``sample``), one column per scalar index, SI units: per
        car ``"{car}.{index}"`` (e.g. ``"MCF.sperling_vertical"``, ``"MCF.guide_wheel_force_max"``;
        ``contact_loss`` as 0 or 1), ``"beam.*"`` over the spans and ``"span{k}.*"`` per span.
        Failed samples are rows of NaN.
    seeds : pandas.Series
        The irregularity seed of every sample.
    failed : pandas.Series
        Why each failed sample failed (e.g. a divergence), by sample; empty when none did.
    scenario_base : Scenario
        The scenario every sample ran (with its own irregularity seed).
    seed : int
        The study's seed.
    """

    indices: pandas.DataFrame
    seeds: pandas.Series
    failed: pandas.Series
    scenario_base: Scenario
    seed: int
    settings: dict[str, Any] = field(default_factory=dict)
    #: Kept channels by name, shape (samples, times), low-passed and decimated (NaN rows
    #: for failed samples); empty unless asked for with ``channels=``.
    channels: dict[str, FloatArray] = field(default_factory=dict)
    #: Samples per second of the kept channels (Hz).
    channel_rate: float | None = None
    #: When the study's result was assembled (UTC, ISO 8601), for its provenance.
    created: str = field(default_factory=lambda: datetime.now(UTC).isoformat(timespec="seconds"))
    #: Samples whose checkpoint file did not parse, verify or hold the study's sample, by
    #: sample, with the reason: they were run again (their table rows are the new runs').
    recomputed: pandas.Series = field(default_factory=lambda: _empty_series("reason"))

    def summary(self) -> pandas.DataFrame:
        """Return mean, std, p5, p50, p95 (and the count of finished samples) per index.

        ``std`` is the sample standard deviation (ddof = 1); the percentiles interpolate
        linearly between order statistics (NumPy's default).
        """
        import pandas as pd

        ok = self.indices.drop(index=self.failed.index, errors="ignore")
        return pd.DataFrame(_statistics(ok))

    def scenario(self, sample: int) -> Scenario:
        """Return the scenario of one sample (its irregularity seed set), for a full run."""
        seed = int(self.seeds.loc[sample])
        return self.scenario_base.replace(irregularity={"seed": seed})

    def to_xarray(self) -> xarray.Dataset:
        """Return the table as an ``xarray.Dataset`` over the dimension ``sample``."""
        import xarray as xr

        ds = xr.Dataset(
            {name: ("sample", self.indices[name].to_numpy()) for name in self.indices.columns},
            coords={"sample": self.indices.index.to_numpy()},
        )
        ds["seed"] = ("sample", self.seeds.reindex(self.indices.index).to_numpy())
        if self.channels and self.channel_rate:
            n_t = next(iter(self.channels.values())).shape[1]
            ds = ds.assign_coords(time=np.arange(n_t) / self.channel_rate)
            for name, data in self.channels.items():
                ds[name] = (("sample", "time"), data)
        ds["failed"] = ("sample", self.indices.index.isin(self.failed.index))
        from monorail import __version__

        ds.attrs.update(
            {
                "software": "monorail",
                "version": __version__,
                "created": self.created,
                "study_seed": self.seed,
                "scenario_toml": self.scenario_base.to_toml(),
                "settings": json.dumps(self.settings),
            }
        )
        return ds

    def __repr__(self) -> str:
        n, k = self.indices.shape
        return f"MonteCarloResult({n} samples, {k} indices, {len(self.failed)} failed)"


def _assemble(
    scenario: Scenario,
    seed: int,
    settings: _Settings,
    samples: Sequence[int],
    columns: list[str] | None,
    done: dict[int, _Sample],
    channel_rate: float | None = None,
) -> MonteCarloResult:
    import pandas as pd

    columns = columns or []
    index = pd.Index(list(samples), name="sample")
    rows = np.full((len(samples), len(columns)), np.nan)
    for r, i in enumerate(samples):
        values = done[i].values
        if values is not None:
            rows[r] = values
    failed = {i: done[i].error for i in samples if done[i].error is not None}
    kept: dict[str, FloatArray] = {}
    series = [done[i].channels for i in samples]
    length = next((len(c[0]) for c in series if c), 0)
    for k, name in enumerate(settings.channels):
        data = np.full((len(samples), length), np.nan)
        for r, c in enumerate(series):
            if c:
                data[r] = c[k]
        kept[name] = data
    return MonteCarloResult(
        indices=pd.DataFrame(rows, index=index, columns=columns),
        seeds=pd.Series([done[i].seed for i in samples], index=index, name="seed"),
        failed=pd.Series(failed, dtype=object, name="error").rename_axis("sample"),
        scenario_base=scenario,
        seed=seed,
        settings=settings.native(),
        channels=kept,
        channel_rate=channel_rate,
    )


# ----------------------------------------------------------------------------- monte carlo


def _chunks(samples: list[int], size: int) -> list[list[int]]:
    return [samples[k : k + size] for k in range(0, len(samples), size)]


class CheckpointRecomputed(UserWarning):
    """Checkpoint files that did not parse or verify: their samples were run again."""


class _Study:
    """The bookkeeping of one study: what is done, what is left, and its table at the end.

    Done samples come from the checkpoint and as chunks finish.
    """

    def __init__(
        self,
        scenario: Scenario,
        n: int,
        seed: int,
        settings: _Settings,
        checkpoint: Path | None,
        bar: _Progress,
    ) -> None:
        self.scenario, self.seed, self.settings, self.bar = scenario, seed, settings, bar
        self.json = scenario.to_json()
        # Built here, before anything is created or submitted: what every sample would
        # refuse (a bad setting, channel or step) is refused now, naming the field.
        self.batch = _batch(self.json, settings)
        self.channel_rate: float = self.batch.kept_sample_rate()
        # Known from the model: what every sample, from a checkpoint or an executor, holds.
        self.columns: list[str] = list(self.batch.columns() or [])
        self.samples = list(range(n))
        self.store = (
            None
            if checkpoint is None
            else _Checkpoint(checkpoint, scenario, seed, settings, self.columns)
        )
        self.done: dict[int, _Sample] = {}
        #: Samples whose checkpoint file was not read, and why (they are run again).
        self.recomputed: dict[int, str] = {}
        if self.store is not None:
            self.done, self.recomputed = self.store.load(self.samples)
        self.todo = [i for i in self.samples if i not in self.done]
        self.lock = threading.Lock()
        if self.recomputed:
            first = next(iter(self.recomputed.items()))
            warnings.warn(
                f"checkpoint: {len(self.recomputed)} sample(s) run again, their files not "
                f"read (e.g. sample {first[0]}: {first[1]}) in {shown(self.store.dir)}",
                CheckpointRecomputed,
                stacklevel=3,
            )
        if self.done:
            bar.advance(len(self.done))

    def finished(self, s: _Sample) -> None:
        with self.lock:
            self.done[s.sample] = s
            if self.store is not None:
                self.store.store(s)
            self.bar.advance()

    def on_chunk(self, chunk: list[int], result: Any) -> None:
        """Take a chunk's samples once all of them are what the study asked for."""
        problem = self._chunk_problem(chunk, result)
        if problem is not None:
            raise ValueError(f"executor: the chunk of samples {echo(chunk)} came back {problem}")
        for s in result[1]:
            self.finished(s)

    def _chunk_problem(self, chunk: list[int], result: Any) -> str | None:
        if not (isinstance(result, tuple | list) and len(result) == 3):
            return f"as {echo(result)}, not (columns, samples, rate)"
        columns, outs, _rate = result
        if list(columns or []) != self.columns:
            n = len(columns) if isinstance(columns, list | tuple) else echo(columns)
            return f"with {n} columns, not the study's {len(self.columns)}"
        if not isinstance(outs, list) or len(outs) != len(chunk):
            n = len(outs) if isinstance(outs, list) else echo(outs)
            return f"with {n} samples, not {len(chunk)}"
        if not all(isinstance(o, _Sample) for o in outs):
            return "with something else than samples"
        if sorted(o.sample for o in outs if _is_int(o.sample)) != chunk:
            return "with other samples than those sent"
        n_channels = len(self.settings.channels)
        for o in outs:
            problem = _sample_problem(o, o.sample, self.seed, self.columns, n_channels)
            if problem is not None:
                return f"with sample {o.sample} that {problem}"
        return None

    def submit(
        self, executor: Any, size: int, threads: int, stop: threading.Event | None
    ) -> list[tuple[Any, _Study, list[int]]]:
        if isinstance(executor, ThreadPoolExecutor):
            fn, args = _run_batch, (self.batch, self.seed)
        else:
            fn, args = _run_chunk, (self.json, self.settings, self.seed)
        return [(chunk, fn, (*args, chunk, threads, stop)) for chunk in _chunks(self.todo, size)]

    def run_threads(self, workers: int | None) -> None:
        """Run what is left on the core's thread pool (``None``: one thread per core)."""
        if not self.todo:
            return
        batch = self.batch

        def on_sample(i: int, s: int, values: Any, error: str | None, channels: Any) -> None:
            self.finished(_make_sample(i, s, values, error, channels))

        batch.run(self.seed, self.todo, workers or 0, on_sample)

    def result(self) -> MonteCarloResult:
        r = _assemble(
            self.scenario,
            self.seed,
            self.settings,
            self.samples,
            self.columns,
            self.done,
            self.channel_rate,
        )
        import pandas as pd

        r.recomputed = pd.Series(self.recomputed, dtype=object, name="reason").rename_axis("sample")
        return r


#: After an error or Ctrl-C, how long (s) chunks still running may take to be handed over
#: (thread chunks end within 0.1 s of the stop event); the study returns then.
_INTERRUPT_GRACE_S = 1.0


def _submit_all(
    executor: Any, work: list[tuple[list[int], Callable[..., Any], tuple[Any, ...], _Study]]
) -> list[tuple[Any, _Study, list[int]]]:
    """Submit every chunk and check that what comes back is a future.

    On a failure, what was submitted is cancelled and the error names the executor.
    """
    futures: list[tuple[Any, _Study, list[int]]] = []
    try:
        for chunk, fn, args, study in work:
            try:
                future = executor.submit(fn, *args)
            except Exception as err:  # a shut-down pool, a submit of another signature
                raise ValueError(
                    f"executor: submit(fn, *args) failed ({type(err).__name__}: {echo(str(err))})"
                ) from None
            if not all(callable(getattr(future, m, None)) for m in ("done", "result")):
                raise ValueError(
                    "executor: submit() must return a future with done() and result(), "
                    f"got {echo(future)}"
                )
            futures.append((future, study, chunk))
    except BaseException:
        for f, _, _ in futures:
            _cancel(f)
        raise
    return futures


def _cancel(future: Any) -> None:
    cancel = getattr(future, "cancel", None)
    if callable(cancel):
        with contextlib.suppress(Exception):
            cancel()


def _run_on(
    executor: Any,
    studies: list[_Study],
    size: int,
    threads: int,
    stop: threading.Event | None,
) -> None:
    work = [
        (chunk, fn, args, st)
        for st in studies
        for chunk, fn, args in st.submit(executor, size, threads, stop)
    ]
    try:
        futures = _submit_all(executor, work)
    except BaseException:
        if stop is not None:
            stop.set()  # the chunks already running on threads end within 0.1 s
        raise
    _wait_all(futures, stop)


def _wait_all(
    futures: list[tuple[Any, _Study, list[int]]], stop: threading.Event | None = None
) -> None:
    """Hand each chunk's result to its study as it finishes.

    concurrent.futures and Dask futures both have ``done()``, ``result()`` and ``cancel()``.
    On an error or Ctrl-C: ``stop`` is set (chunks running on threads end within 0.1 s),
    what has not started is cancelled, the chunks that finish within
    :data:`_INTERRUPT_GRACE_S` are still handed over (to their checkpoint), and the first
    error is re-raised.
    """
    pending = list(futures)
    try:
        while pending:
            finished = [p for p in pending if p[0].done()]
            if not finished:
                time.sleep(0.02)
                continue
            for p in finished:
                pending.remove(p)
                p[1].on_chunk(p[2], p[0].result())
    except BaseException:
        if stop is not None:
            stop.set()
        for f, _, _ in pending:
            _cancel(f)
        deadline = time.monotonic() + _INTERRUPT_GRACE_S
        while pending and time.monotonic() < deadline:
            for p in list(pending):
                with contextlib.suppress(Exception):  # the first error is re-raised below
                    if not p[0].done():
                        continue
                    pending.remove(p)
                    cancelled = getattr(p[0], "cancelled", None)
                    if not (callable(cancelled) and cancelled()):
                        p[1].on_chunk(p[2], p[0].result())
            time.sleep(0.02)
        raise


def _executor_threads(executor: Any) -> threading.Event | None:
    """Return a stop event for a thread executor (its chunks do not see Ctrl-C), else None."""
    return threading.Event() if isinstance(executor, ThreadPoolExecutor) else None


def _checked_executor(executor: Any) -> Any:
    """Return ``executor`` after checking it has ``submit``.

    Its futures are checked as they come (:func:`_submit_all`).
    """
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise ValueError(
            "executor: must have submit(fn, *args) returning futures (a concurrent.futures "
            f"executor, a Dask distributed.Client), got {echo(executor)}"
        )
    return executor


def _checked_progress(progress: Any) -> bool | Callable[[int, int], object]:
    if isinstance(progress, bool | np.bool_):
        return bool(progress)
    if callable(progress):
        return progress  # type: ignore[no-any-return]
    raise ValueError(
        f"progress: must be True, False or a callable (done, total), got {echo(progress)}"
    )


def _checked_checkpoint(checkpoint: Any) -> Path | None:
    if checkpoint is None:
        return None
    if not isinstance(checkpoint, str | os.PathLike):
        raise ValueError(f"checkpoint: must be a directory path, got {echo(checkpoint)}")
    text = os.fsdecode(os.fspath(checkpoint))
    if not text or "\0" in text:
        raise ValueError(f"checkpoint: must be a directory path, got {echo(text)}")
    return Path(text)


def _chunk_size(chunk_size: int | None) -> int:
    # One sample per chunk by default: a sample is a whole run (about a second), so the
    # per-chunk cost (a pickled scenario of a few kB, a cached model) is negligible, and each
    # sample reaches the checkpoint as soon as it finishes.
    return 1 if chunk_size is None else _count(chunk_size, "chunk_size", 1, MAX_SAMPLES)


def monte_carlo(
    scenario: Scenario,
    n_samples: int,
    seed: int = 0,
    workers: int | None = None,
    executor: Any = None,
    progress: bool | Callable[[int, int], object] = True,
    checkpoint: str | Path | None = None,
    *,
    chunk_size: int | None = None,
    segment: float = 5.0,
    band: tuple[float, float] = (0.5, 40.0),
    method: str = "fft",
    lowpass_hz: float | None = None,
    channels: Sequence[str] | None = None,
    decimate: int = 10,
) -> MonteCarloResult:
    """Run ``n_samples`` irregularity realizations of one scenario and keep their indices.

    Parameters
    ----------
    scenario : Scenario
        What every sample runs; ``irregularity.seed`` is replaced per sample.
    n_samples : int
        Samples 0 .. n_samples - 1 (at most 1e6).
    seed : int
        The study's seed in [0, 2^63): sample ``i`` uses ``sample_seed(seed, i)``.
    workers : int, optional
        Threads of the core's pool (default: one per core). With ``executor``: threads per
        submitted chunk (default 1).
    executor : concurrent.futures.Executor-like, optional
        Anything with ``submit(fn, *args)`` returning futures with ``done()``, ``result()``
        and ``cancel()``: a ``ProcessPoolExecutor``, a Dask ``distributed.Client``. Chunks of
        sample indices are submitted to it; the model is built once per worker.
    progress : bool or callable
        ``True``: a progress bar (samples done, rate, ETA) on a terminal's stderr; a callable
        is called with ``(done, total)`` after every sample.
    checkpoint : path, optional
        A directory keeping every finished sample (atomically, one file each, under a key of
        the scenario, seed, settings and package version). Run the same study again and it
        resumes: samples on disk are read, not run again; a changed study never reads them.
    chunk_size : int, optional
        Samples per submitted chunk with ``executor`` (default 1; a sample is a whole run).
    segment, band, method, lowpass_hz
        Index settings, as :meth:`monorail.Result.indices`.
    channels : list of str, optional
        Channels to keep from every sample (names as :attr:`monorail.Result.channels`), in
        :attr:`MonteCarloResult.channels`; low-passed at 0.8 times the decimated Nyquist
        frequency (-3 dB there) and decimated by ``decimate`` (10: 1 kHz to 100 Hz, low-passed
        at 40 Hz, the top of the comfort band).
        Memory and checkpoints grow with them; the indices alone do not.
    decimate : int
        Keep every ``decimate``-th sample of the kept channels, in [1, 1000].

    Returns
    -------
    MonteCarloResult
        A failed (diverged) sample is a row of NaN with its message in ``.failed``; the study
        goes on.
    """
    if workers is not None:
        workers = _count(workers, "workers", 1, 1024)
    size = _chunk_size(chunk_size)
    executor = _checked_executor(executor)
    progress = _checked_progress(progress)
    settings = _settings(segment, band, method, lowpass_hz, channels, decimate)
    study = _Study(
        *_study_args(scenario, n_samples, seed, checkpoint, settings),
        _Progress(_count(n_samples, "n_samples", 1, MAX_SAMPLES), progress, "monte carlo"),
    )
    if executor is None:
        study.run_threads(workers)
    elif study.todo:
        _run_on(executor, [study], size, workers or 1, _executor_threads(executor))
    return study.result()


def _study_args(
    scenario: Scenario,
    n_samples: int,
    seed: int,
    checkpoint: str | Path | None,
    settings: _Settings,
) -> tuple[Scenario, int, int, _Settings, Path | None]:
    """Check a study's arguments (naming the one at fault) and return them for a study."""
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario: must be a monorail.Scenario, got {type(scenario).__name__}")
    n = _count(n_samples, "n_samples", 1, MAX_SAMPLES)
    return scenario, n, _seed(seed), settings, _checked_checkpoint(checkpoint)


def _settings(
    segment: float = 5.0,
    band: tuple[float, float] = (0.5, 40.0),
    method: str = "fft",
    lowpass_hz: float | None = None,
    channels: Sequence[str] | None = None,
    decimate: int = 10,
) -> _Settings:
    """Return a study's reduction settings, normalized (equal settings, equal keys).

    Types and physical ranges are checked here, naming the argument, as
    :meth:`monorail.Result.indices` checks them; what depends on the record (the band and the
    cut-off below its Nyquist frequency, the segment resolving the band) by the core.
    """
    names = () if channels is None else tuple(channels)
    if isinstance(channels, str) or not all(isinstance(c, str) for c in names):
        raise ValueError(f"channels: must be a list of channel names, got {echo(channels)}")
    if not isinstance(method, str) or len(method) > 40:
        raise ValueError(f'method: must be one of "fft", "filter", got {echo(method)}')
    cutoff = None if lowpass_hz is None else evaluation._cutoff(lowpass_hz, "lowpass_hz", None)
    return _Settings(
        evaluation._segment(segment),
        evaluation._band(band),
        method,
        cutoff,
        names,
        _count(decimate, "decimate", 1, 1000),
    )


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
