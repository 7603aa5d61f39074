"""Long time series are drawn through their min/max envelope per pixel column."""

from __future__ import annotations

import numpy as np
import pytest

import monorail

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402

from monorail import plot  # noqa: E402


def brute_force_columns(x: np.ndarray, y: np.ndarray, columns: int) -> list[tuple[float, float]]:
    """(min, max) of y over the samples in each of `columns` equal-width columns of x."""
    width = (x[-1] - x[0]) / columns
    out = []
    for j in range(columns):
        lo, hi = x[0] + j * width, x[0] + (j + 1) * width
        inside = (x >= lo) & ((x < hi) if j < columns - 1 else (x <= x[-1]))
        if inside.any():
            out.append((float(y[inside].min()), float(y[inside].max())))
        else:
            out.append((np.nan, np.nan))
    return out


@pytest.mark.parametrize(("n", "columns"), [(30_001, 900), (5_003, 37), (4_000, 1_999)])
def test_the_envelope_keeps_every_columns_min_and_max(n: int, columns: int) -> None:
    rng = np.random.default_rng(n)
    # Random sample times (no sample on a column boundary, where rounding would decide) and
    # a signal with single-sample spikes, the peaks a plain decimation would lose: each is
    # its column's extreme unless a larger one shares the column.
    x = np.sort(rng.uniform(0.0, 30.0, n))
    y = np.sin(x) + 0.1 * rng.standard_normal(n)
    spikes = rng.choice(n, 25, replace=False)
    y[spikes] += rng.choice([-5.0, 5.0], 25)
    xs, ys = plot.envelope(x, y, columns)
    assert len(xs) <= 2 * columns + 2
    # Only recorded samples, in their order, first and last kept.
    at = np.searchsorted(x, xs)
    assert np.array_equal(x[at], xs) and np.array_equal(y[at], ys)
    assert np.all(np.diff(at) > 0)
    assert at[0] == 0 and at[-1] == n - 1
    # Per column, the drawn points reach exactly the samples' extremes.
    expected = brute_force_columns(x, y, columns)
    drawn = brute_force_columns(xs, ys, columns)
    # The drawn points' range is the same as the samples', so their columns are the same.
    assert xs[0] == x[0] and xs[-1] == x[-1]
    for j, (want, got) in enumerate(zip(expected, drawn, strict=True)):
        if np.isnan(want[0]):
            assert np.isnan(got[0]), j
        else:
            assert got == want, j


def test_short_or_nan_series_are_drawn_as_they_are() -> None:
    x = np.linspace(0.0, 1.0, 100)
    y = np.cos(x)
    xs, ys = plot.envelope(x, y, 50)
    assert np.array_equal(xs, x) and np.array_equal(ys, y)
    y = np.cos(np.linspace(0.0, 1.0, 1000))
    y[10] = np.nan  # a gap stays a gap where it is
    xs, ys = plot.envelope(np.linspace(0.0, 1.0, 1000), y, 50)
    assert len(xs) == 1000 and np.isnan(ys[10])


def test_a_long_record_is_drawn_with_at_most_two_points_per_pixel_column() -> None:
    s = monorail.Scenario.default().replace(
        train={"cars": 1}, route={"n_spans": 1}, solver={"t_end": 4.0}
    )
    r = monorail.simulate(s)
    fig = Figure(figsize=(9, 4.5), dpi=100)  # 900 pixel columns
    ax = fig.add_subplot()
    plot.car_body_accelerations(r, "MCF", ax=ax)
    assert len(r.t) > 2 * 900  # long enough to be decimated
    for line, direction in zip(ax.lines[:2], ("vertical", "lateral"), strict=True):
        a = r.channel(f"MCF.car_body.acceleration.{direction}")
        x, y = line.get_data()
        assert len(x) <= 2 * 900 + 2
        assert y.max() == a.max() and y.min() == a.min()  # the peaks stay visible
        assert x[0] == r.t[0] and x[-1] == r.t[-1]
