"""Monte Carlo studies over irregularity realizations, and parameter sweeps.

A study runs one scenario many times, each *sample* with its own irregularities, and keeps
the scalar indices of every sample (:meth:`monorail.Result.indices`, flattened to columns such
as ``"MCF.sperling_vertical"``). Sample ``i`` of a study seeded ``seed`` runs with
``irregularity.seed = sample_seed(seed, i)``, a function of the two numbers alone, so a study
gives bitwise the same table on any number of threads, on any executor and in any order, and
:meth:`MonteCarloResult.scenario` rebuilds any one sample for a full run.

- :func:`monte_carlo`: one scenario, ``n_samples`` samples, on the core's thread pool or an
  executor (``concurrent.futures.ProcessPoolExecutor``, a Dask ``distributed.Client``), with
  an optional checkpoint directory that makes an interrupted study resumable;
- :func:`sweep`: the same over the values of one scenario field, or a grid of two.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import sys
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from monorail import _native, evaluation
from monorail._files import atomic_write
from monorail.scenario import Scenario

if TYPE_CHECKING:
    import pandas
    import xarray

__all__ = ["MonteCarloResult", "monte_carlo", "sample_seed", "sweep"]

FloatArray = npt.NDArray[np.float64]

#: Most samples of one study (a sample is a whole run; a million is weeks of machine time).
MAX_SAMPLES = 1_000_000
#: Checkpoint file layout version: a change makes old checkpoints unreadable, never misread.
_CHECKPOINT_FORMAT = 1


def sample_seed(seed: int, sample: int) -> int:
    """Return the irregularity seed of sample ``sample`` of a study seeded ``seed``."""
    return int(_native.sample_seed(_seed(seed), _count(sample, "sample", 0, MAX_SAMPLES - 1)))


def _count(value: Any, name: str, low: int, high: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ValueError(f"{name}: must be an integer in [{low}, {high}], got {value!r:.80}")
    if not low <= int(value) <= high:
        raise ValueError(f"{name}: must be an integer in [{low}, {high}], got {value}")
    return int(value)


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
    batch = _batch(scenario_json, settings)
    out: list[_Sample] = []

    def keep(sample: int, s: int, values: Any, error: str | None, channels: Any) -> None:
        out.append(_make_sample(sample, s, values, error, channels))

    batch.run(seed, samples, threads, keep, stop)
    return batch.columns(), out, batch.kept_sample_rate()


# ------------------------------------------------------------------------------ checkpoint


class _Checkpoint:
    """Finished samples of one study on disk, one file each, written atomically.

    The study's key hashes the scenario, the seed, the index settings, the package version
    and the file format; samples live in ``DIR/<key>/sample-<i>.json`` and each file repeats
    the key and its sample number, so a changed scenario never reads old samples and a
    stray file is never mixed in.
    """

    def __init__(self, root: Path, scenario: Scenario, seed: int, settings: _Settings) -> None:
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
        self.dir = Path(root) / self.key
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise ValueError(f"checkpoint: cannot create {str(self.dir)!r} ({err})") from None
        study = self.dir / "study.json"
        if not study.exists():
            atomic_write(study, lambda tmp: tmp.write_text(text, encoding="utf-8"))

    def _path(self, sample: int) -> Path:
        return self.dir / f"sample-{sample:07d}.json"

    def load(self, samples: Sequence[int]) -> tuple[list[str] | None, dict[int, _Sample]]:
        columns: list[str] | None = None
        done: dict[int, _Sample] = {}
        for i in samples:
            try:
                d = json.loads(self._path(i).read_text(encoding="utf-8"))
            except (OSError, ValueError):
                continue  # not run yet (atomic writes leave no partial file)
            if d.get("key") != self.key or d.get("sample") != i:
                continue
            done[i] = _Sample(i, int(d["seed"]), d["values"], d["error"], d.get("channels"))
            columns = columns or d.get("columns")
        return columns, done

    def store(self, s: _Sample, columns: list[str] | None) -> None:
        record = {"key": self.key, "columns": columns, **s.__dict__}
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
        checkpoint: str | Path | None,
        bar: _Progress,
    ) -> None:
        self.scenario, self.seed, self.settings, self.bar = scenario, seed, settings, bar
        self.json = scenario.to_json()
        # Built here, before anything is created or submitted: what every sample would
        # refuse (a bad setting, channel or step) is refused now, naming the field.
        self.batch = _batch(self.json, settings)
        self.channel_rate: float = self.batch.kept_sample_rate()
        self.samples = list(range(n))
        self.store = (
            None if checkpoint is None else _Checkpoint(Path(checkpoint), scenario, seed, settings)
        )
        self.columns, self.done = self.store.load(self.samples) if self.store else (None, {})
        self.todo = [i for i in self.samples if i not in self.done]
        self.lock = threading.Lock()
        if self.done:
            bar.advance(len(self.done))

    def finished(self, columns: list[str] | None, s: _Sample) -> None:
        with self.lock:
            self.columns = self.columns or columns
            self.done[s.sample] = s
            if self.store is not None:
                self.store.store(s, self.columns)
            self.bar.advance()

    def on_chunk(self, result: tuple[list[str] | None, list[_Sample], float]) -> None:
        columns, outs, _rate = result
        for s in outs:
            self.finished(columns, s)

    def submit(
        self, executor: Any, size: int, threads: int, stop: threading.Event | None
    ) -> list[tuple[Any, _Study]]:
        args = (self.json, self.settings, self.seed)
        return [
            (executor.submit(_run_chunk, *args, chunk, threads, stop), self)
            for chunk in _chunks(self.todo, size)
        ]

    def run_threads(self, workers: int | None) -> None:
        """Run what is left on the core's thread pool (``None``: one thread per core)."""
        if not self.todo:
            return
        batch = self.batch

        def on_sample(i: int, s: int, values: Any, error: str | None, channels: Any) -> None:
            self.finished(batch.columns(), _make_sample(i, s, values, error, channels))

        batch.run(self.seed, self.todo, workers or 0, on_sample)

    def result(self) -> MonteCarloResult:
        return _assemble(
            self.scenario,
            self.seed,
            self.settings,
            self.samples,
            self.columns,
            self.done,
            self.channel_rate,
        )


def _wait_all(futures: list[tuple[Any, _Study]], stop: threading.Event | None = None) -> None:
    """Hand each chunk's result to its study as it finishes.

    concurrent.futures and Dask futures both have ``done()``, ``result()`` and ``cancel()``.
    On an error or Ctrl-C: ``stop`` is set (chunks running on threads end within 0.1 s),
    what has not started is cancelled, every chunk that did finish is still handed over
    (to its checkpoint), and the first error is re-raised.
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
                p[1].on_chunk(p[0].result())
    except BaseException:
        if stop is not None:
            stop.set()
        for f, _ in pending:
            f.cancel()
        for f, study in pending:
            try:
                if not f.cancelled():
                    study.on_chunk(f.result(timeout=30))
            except BaseException:  # noqa: BLE001, S110 - the first error is re-raised below
                pass
        raise


def _executor_threads(executor: Any) -> threading.Event | None:
    """Return a stop event for a thread executor (its chunks do not see Ctrl-C), else None."""
    return threading.Event() if isinstance(executor, ThreadPoolExecutor) else None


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
    settings = _settings(segment, band, method, lowpass_hz, channels, decimate)
    study = _Study(
        *_study_args(scenario, n_samples, seed, checkpoint, settings),
        _Progress(_count(n_samples, "n_samples", 1, MAX_SAMPLES), progress, "monte carlo"),
    )
    if executor is None:
        study.run_threads(workers)
    elif study.todo:
        stop = _executor_threads(executor)
        _wait_all(study.submit(executor, size, workers or 1, stop), stop)
    return study.result()


def _study_args(
    scenario: Scenario,
    n_samples: int,
    seed: int,
    checkpoint: str | Path | None,
    settings: _Settings,
) -> tuple[Scenario, int, int, _Settings, str | Path | None]:
    """Check a study's arguments (naming the one at fault) and return them for a study."""
    if not isinstance(scenario, Scenario):
        raise ValueError(f"scenario: must be a monorail.Scenario, got {type(scenario).__name__}")
    n = _count(n_samples, "n_samples", 1, MAX_SAMPLES)
    return scenario, n, _seed(seed), settings, checkpoint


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
        raise ValueError(f"channels: must be a list of channel names, got {channels!r:.80}")
    if not isinstance(method, str):
        raise ValueError(f'method: must be "fft" or "filter", got {method!r:.80}')
    cutoff = None if lowpass_hz is None else evaluation._cutoff(lowpass_hz, "lowpass_hz", None)
    return _Settings(
        evaluation._segment(segment),
        evaluation._band(band),
        method,
        cutoff,
        names,
        _count(decimate, "decimate", 1, 1000),
    )


# ----------------------------------------------------------------------------------- sweep


def _set_field(data: dict[str, Any], dotted: str, value: Any) -> None:
    """Set a dotted scenario field.

    Tables by name, lists by index: ``"alignment.radius"``, ``"irregularity.running.scale"``,
    ``"alignment.slope_changes.0.grade_percent"``.
    """
    if not isinstance(dotted, str) or "." not in dotted:
        raise ValueError(
            f"parameter: must be a dotted field like 'alignment.radius', got {dotted!r:.80}"
        )
    if dotted == "irregularity.seed":
        raise ValueError(
            "parameter: irregularity.seed is set per sample from the study's seed; "
            "sweep the study's seed instead (monte_carlo(seed=...))"
        )
    *path, name = dotted.split(".")
    table: Any = data
    for k, part in enumerate(path):
        where = ".".join(path[: k + 1])
        if isinstance(table, list) and part.isdigit() and int(part) < len(table):
            table = table[int(part)]
        elif isinstance(table, dict) and isinstance(table.get(part), dict | list):
            table = table[part]
        else:
            raise ValueError(f"parameter: the scenario has no table {where!r:.80}")
    if not isinstance(table, dict) or name not in table:
        known = ", ".join(sorted(table)) if isinstance(table, dict) else "a list"
        raise ValueError(f"parameter: {'.'.join(path)} has no field {name!r:.40} (fields: {known})")
    table[name] = value.item() if isinstance(value, np.generic) else value


#: Options of :func:`sweep`, as :func:`monte_carlo` takes them (its kept channels excepted:
#: a sweep returns one table of indices).
_SWEEP_OPTIONS = (
    "seed", "workers", "executor", "progress", "checkpoint", "chunk_size",
    "segment", "band", "method", "lowpass_hz",
)  # fmt: skip


def sweep(
    scenario: Scenario,
    parameter: str | Sequence[str],
    values: Sequence[Any] | Sequence[Sequence[Any]],
    n_samples: int = 1,
    **monte_carlo_options: Any,
) -> pandas.DataFrame:
    """Run a study at every value of a scenario field (or every pair of a grid of two).

    Parameters
    ----------
    scenario : Scenario
        The base scenario.
    parameter : str or list of two str
        Dotted scenario fields, e.g. ``"alignment.radius"``, ``"alignment.grade_after_percent"``,
        ``"alignment.offset_d"``, ``"train.speed_kmh"``, ``"irregularity.running.scale"``,
        ``"alignment.slope_changes.0.grade_percent"`` (lists by index); two for a grid.
        ``irregularity.seed`` is refused: every sample sets it from the study's seed.
    values : list, or a list of two lists
        The field's values (in the field's own unit, no value twice), or one list per field
        of a grid.
    n_samples : int
        Samples per value (each case uses the same study seed, so case ``k`` and case ``j``
        see the same irregularities: differences between cases are the parameter's).
    **monte_carlo_options
        ``seed``, ``workers``, ``executor``, ``progress``, ``checkpoint``, ``chunk_size`` and
        the index settings ``segment``, ``band``, ``method``, ``lowpass_hz``, as
        :func:`monte_carlo` (kept channels are not offered: use :func:`monte_carlo` per case).
        Without an executor, the cases run side by side on a pool of ``workers`` threads
        (default: one per core), one thread each.

    Returns
    -------
    pandas.DataFrame
        One row per (value, sample), indexed by the field name(s) and ``sample``; failed
        samples are rows of NaN, and the column ``failed`` holds their messages (None).
    """
    import pandas as pd

    names, grids = _sweep_grid(parameter, values)
    unknown = set(monte_carlo_options) - set(_SWEEP_OPTIONS)
    if unknown:
        raise ValueError(f"sweep: unknown option(s) {sorted(unknown)}; allowed: {_SWEEP_OPTIONS}")
    options = dict(monte_carlo_options)
    n = _count(n_samples, "n_samples", 1, MAX_SAMPLES)
    workers = options.get("workers")
    workers = None if workers is None else _count(workers, "workers", 1, 1024)
    size = _chunk_size(options.get("chunk_size"))
    settings = _settings(
        **{k: options[k] for k in ("segment", "band", "method", "lowpass_hz") if k in options}
    )
    cases = list(itertools.product(*grids))
    scenarios = []
    for case in cases:
        data = scenario.to_dict()
        for name, value in zip(names, case, strict=True):
            _set_field(data, name, value)
        try:
            scenarios.append(Scenario(data))
        except ValueError as err:
            shown = ", ".join(f"{k} = {v!r}" for k, v in zip(names, case, strict=True))
            raise ValueError(f"{shown}: {err}") from None
    bar = _Progress(len(cases) * n, options.get("progress", True), "sweep")
    seed, checkpoint = options.get("seed", 0), options.get("checkpoint")
    studies = [_Study(*_study_args(sc, n, seed, checkpoint, settings), bar) for sc in scenarios]
    executor = options.get("executor")
    if executor is None:
        # The cases are different models: run them side by side, one thread each, on a
        # thread pool (the core releases the GIL), rather than one after another.
        stop = threading.Event()
        with ThreadPoolExecutor(max_workers=workers or os.cpu_count() or 1) as pool:
            _wait_all([f for st in studies for f in st.submit(pool, size, 1, stop)], stop)
    else:
        stop = _executor_threads(executor)
        _wait_all(
            [f for st in studies for f in st.submit(executor, size, workers or 1, stop)], stop
        )
    frames = []
    for case, study in zip(cases, studies, strict=True):
        result = study.result()
        frame = result.indices.copy()
        frame["failed"] = [result.failed.get(i) for i in frame.index]
        for name, value in zip(names, case, strict=True):
            frame[name] = value
        frames.append(frame.reset_index())
    table = pd.concat(frames, ignore_index=True)
    return table.set_index([*names, "sample"])


def _sweep_grid(parameter: Any, values: Any) -> tuple[list[str], list[list[Any]]]:
    """Return the swept fields and their value lists, checked (naming what is wrong)."""
    if isinstance(parameter, str):
        names, grids = [parameter], [values]
    elif isinstance(parameter, list | tuple) and len(parameter) == 2:
        names = list(parameter)
        if not (isinstance(values, list | tuple) and len(values) == 2):
            raise ValueError(
                f"values: must be two lists for the fields {names}, got {values!r:.80}"
            )
        grids = list(values)
    else:
        raise ValueError(f"parameter: must be one field or a list of two, got {parameter!r:.80}")
    out = []
    for name, grid in zip(names, grids, strict=True):
        if isinstance(grid, str | bytes) or not isinstance(grid, Sequence | np.ndarray):
            raise ValueError(f"values: must be a list of values for {name}, got {grid!r:.80}")
        grid = [v.item() if isinstance(v, np.generic) else v for v in grid]
        if not grid:
            raise ValueError(f"values: must not be empty for {name}")
        shown = [json.dumps(v, sort_keys=True, default=str) for v in grid]
        if len(set(shown)) != len(shown):
            raise ValueError(f"values: must not repeat a value for {name}, got {grid!r:.80}")
        out.append(grid)
    return names, out


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
