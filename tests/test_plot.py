"""Plots draw what they say on the axes they are given."""

from __future__ import annotations

import pytest

import monorail

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from monorail import plot  # noqa: E402


@pytest.fixture(scope="module")
def result() -> monorail.Result:
    s = monorail.Scenario.default().replace(
        train={"cars": 1}, route={"n_spans": 3}, solver={"t_end": 8.0, "output_rate": 500.0}
    )
    return monorail.simulate(s)


def test_time_plots_draw_on_the_given_axes_and_mark_the_named_points(result) -> None:
    fig, axes = plt.subplots(4)
    assert plot.car_body_accelerations(result, "MCF", ax=axes[0]) is axes[0]
    assert len(axes[0].lines) >= 2
    # The car's centre passes ZH (= SCP, station 60 m) at (60 + 7.4) / v = 6.07 s < 8 s: one
    # label for both, not two labels printed over each other.
    labels = [t.get_text().strip() for t in axes[0].texts]
    assert "ZH = SCP" in labels and "ZH" not in labels and "SCP" not in labels
    plot.tire_forces(result, "MCF", "guide", ax=axes[1])
    assert len(axes[1].lines) >= 8  # eight guide wheels, plus point markers
    plot.beam_deflection(result, ax=axes[2])
    plot.spectrum(result, "MCF", "lateral", ax=axes[3])
    with pytest.raises(ValueError, match="kind"):
        plot.tire_forces(result, "MCF", "flying")
    plt.close(fig)


def test_alignment_plots(result) -> None:
    fig, axes = plt.subplots(2)
    a = result.scenario.alignment()
    plot.alignment_plan(a, ax=axes[0])
    plot.alignment_profile(a, ax=axes[1])
    assert axes[0].get_title() == "Plan" and len(axes[1].lines) >= 1
    plt.close(fig)


@pytest.mark.parametrize("draw", [plot.alignment_plan, plot.alignment_profile])
def test_coinciding_points_share_one_label_and_distinct_ones_keep_theirs(draw) -> None:
    # D = 0: the SCP at ZH (60 m).
    fig, ax = plt.subplots()
    draw(monorail.Scenario.default().alignment(), ax=ax)
    labels = sorted(t.get_text().strip() for t in ax.texts)
    assert labels == ["HY", "HZ", "YH", "ZH = SCP"]
    plt.close(fig)
    # D = -1 m: the SCP 1 m after ZH, well within a few percent of the span.
    fig, ax = plt.subplots()
    draw(monorail.track.Alignment.compound(offset_d=-1.0), ax=ax)
    labels = sorted(t.get_text().strip() for t in ax.texts)
    assert labels == ["HY", "HZ", "YH", "ZH, SCP"]
    plt.close(fig)
    # D = -20 m: far enough apart for two labels.
    fig, ax = plt.subplots()
    draw(monorail.track.Alignment.compound(offset_d=-20.0), ax=ax)
    labels = sorted(t.get_text().strip() for t in ax.texts)
    assert labels == ["HY", "HZ", "SCP", "YH", "ZH"]
    plt.close(fig)


def test_the_spectrum_has_a_legend_naming_both_curves_and_labelled_axes(result) -> None:
    fig, ax = plt.subplots()
    assert plot.spectrum(result, "MCF", "vertical", ax=ax) is ax
    legend = ax.get_legend()
    assert legend is not None
    texts = [t.get_text() for t in legend.get_texts()]
    assert len(texts) == 2 and "amplitude" in texts[0] and "Sperling" in texts[1]
    (twin,) = [a for a in fig.axes if a is not ax]
    assert "(m/s^2)" in ax.get_ylabel() and "(Hz)" in ax.get_xlabel()
    assert "Sperling" in twin.get_ylabel() and "(-)" in twin.get_ylabel()
    plt.close(fig)


def _profile_line(ax, word: str):
    (twin,) = [a for a in ax.figure.axes if a is not ax]
    (line,) = [ln for ln in twin.lines if word in ln.get_label()]
    return line


def test_the_profile_plots_the_superelevation_in_the_scenario_convention() -> None:
    # The default compound case: a left-hand arc (HY 90 m to YH 150 m) at the 12 % cap,
    # outer side raised, which the scenario's cant_percent writes as +12.
    fig, ax = plt.subplots()
    plot.alignment_profile(monorail.Scenario.default().alignment(), ax=ax)
    line = _profile_line(ax, "superelevation")
    s, e = line.get_data()
    arc = (s > 95.0) & (s < 145.0)
    assert e[arc] == pytest.approx(12.0)
    assert e.min() >= -1e-9
    (twin,) = [a for a in fig.axes if a is not ax]
    assert "superelevation (%)" in twin.get_ylabel()
    plt.close(fig)
    # A right-hand arc with cant_percent = 5 plots +5, and -5 (inner side raised) plots -5.
    for cant in (5.0, -5.0):
        sc = monorail.Scenario.default().replace(
            alignment={
                "kind": "custom",
                "elements": [
                    {"type": "tangent", "length": 40.0},
                    {"type": "clothoid", "length": 20.0},
                    {"type": "arc", "length": 50.0, "radius": -300.0, "cant_percent": cant},
                    {"type": "clothoid", "length": 20.0},
                    {"type": "tangent", "length": 40.0},
                ],
            }
        )
        fig, ax = plt.subplots()
        plot.alignment_profile(sc.alignment(), s=[20.0, 85.0, 150.0], ax=ax)
        assert _profile_line(ax, "superelevation").get_ydata() == pytest.approx([0.0, cant, 0.0])
        plt.close(fig)
