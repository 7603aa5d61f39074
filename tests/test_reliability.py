"""Reliability: bad input is refused before anything runs, in one line naming the field.

A table-driven corpus through the TOML files, the Python API and the CLI; interrupts during
the irregularity synthesis and during a run; output files never partial; a bounded fuzz of
the default scenario; determinism of a run.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import textwrap
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import monorail
from monorail import track

# A refusal in-process takes microseconds to milliseconds (validation only: a preset, the
# alignment's few elements); 2 s leaves room for a loaded CI machine and is far below the
# shortest synthesis or run the bounds would have allowed, so passing it means no work was done.
REFUSE_S = 2.0
# A refused CLI call: interpreter start and imports (about 1 s here) on a loaded machine.
CLI_REFUSE_S = 30.0
# The first words of every error message: a field path, e.g. `alignment.elements[1].type`
# (a key longer than 40 characters cut to 37 and "...").
FIELD = re.compile(r"^(--out|[A-Za-z_][\w-]*(?:\.[\w-]+|\[\d+\])*(?:\.\.\.)?): ")


def assert_one_line_naming(message: str, field: str) -> None:
    assert "\n" not in message.strip(), message
    # The longest allowed message is a field, its range and an 80-character echo (serde's
    # unknown-key errors list every expected key: up to 300).
    assert len(message) < 400, len(message)
    m = FIELD.match(message)
    assert m is not None, message
    assert m.group(1).startswith(field), message


# --- TOML corpus: (scenario text, the field the error must name) -------------------------

NO_IRREGULARITY = "[irregularity]\nenabled = false\n"
CUSTOM = '[alignment]\nkind = "custom"\n'

TOML_CASES: list[tuple[str, str]] = [
    # Sizes: the step count would saturate, the sample count wrap.
    (
        "[solver]\ndt = 1e-4\nt_end = 1e300\noutput_rate = 10000\n" + NO_IRREGULARITY,
        "solver.t_end",
    ),
    ("[solver]\ndt = 1e-12\n", "solver.dt"),
    ("[solver]\ndt = 5e-324\n", "solver.dt"),
    ("[solver]\ndt = 0.02\n", "solver.dt"),
    ("[solver]\ndt = -1e-4\n", "solver.dt"),
    ("[solver]\ndt = nan\n", "solver.dt"),
    ("[solver]\nt_end = 9000\ndt = 1e-4\n", "solver.dt"),  # 9e7 steps
    ("[solver]\nt_end = 1e9\n", "solver.t_end"),
    ("[solver]\nt_end = 0.01\n", "solver.t_end"),  # shorter than the indices resolve
    ("[solver]\nt_end = -1\n", "solver.t_end"),
    ("[solver]\ngravity = 0\n", "solver.gravity"),
    ("[solver]\ngravity = nan\n", "solver.gravity"),
    ("[solver]\ngravity = inf\n", "solver.gravity"),
    ("[solver]\noutput_rate = 50\n", "solver.output_rate"),
    ("[solver]\noutput_rate = 1e9\n", "solver.output_rate"),
    ('[solver]\nintegrator = "rk4"\n', "solver.integrator"),
    ("[solver]\ncolour = 1\n", "solver.colour"),
    ("[train]\nspeed_kmh = 0\n", "train.speed_kmh"),
    ("[train]\nspeed_kmh = 0.1\n", "solver.t_end"),  # the default t_end would be 3.4 hours
    ("[train]\nspeed_kmh = 1e-300\n[solver]\nt_end = 1\n", "train.speed_kmh"),  # a crawl
    ('[train]\nspeed_kmh = "fast"\n', "train.speed_kmh"),
    ("[train]\nspeed_kmh = 1979-05-27\n", "train.speed_kmh"),
    ('[train]\nload_case = "AW9"\n', "train.load_case"),
    ("[train]\ncars = 0\n", "train.cars"),
    ("[train]\ncars = 7\n", "train.cars"),
    ("[train]\ncars = -1\n", "train.cars"),
    ('[train]\npreset = "x"\n', "train.preset"),
    ('[train]\npreset_file = "/dev/zero"\n', "train.preset_file"),
    ('[train]\npreset_file = "/nonexistent/train.toml"\n', "train.preset_file"),
    ("[route]\nspan_length = 1e308\n", "route.span_length"),
    ("[route]\nspan_length = 2.0\n", "route.span_length"),
    ("[route]\nn_spans = 0\n", "route.n_spans"),
    ("[route]\nn_spans = 2.5\n", "route.n_spans"),
    ("[route]\nn_modes = 201\n", "route.n_modes"),
    ("[route]\napproach = -1\n", "route.approach"),
    ("[route]\nexit = 1e9\n", "route.exit"),
    ('[route]\nbeam = "nowhere"\n', "route.beam"),
    ('[route]\ntheory = "bernoulli"\n', "route.theory"),
    ("[alignment]\nlead_tangent = 1e9\n", "alignment.lead_tangent"),
    ("[alignment]\noffset_d = 1e308\n", "alignment.offset_d"),
    ("[alignment]\nvertical_radius = 1e308\n", "alignment.vertical_radius"),
    ("[alignment]\nvertical_radius = 0\n", "alignment.vertical_radius"),
    ("[alignment]\nradius = 5\n", "alignment.radius"),
    ("[alignment]\ngrade_after_percent = 12\n", "alignment.grade_after_percent"),
    ("[alignment]\ncant_percent = 30\n", "alignment.cant_percent"),
    ('[alignment]\nkind = "spiral"\n', "alignment.kind"),
    ("[alignment]\ntransition_length = 5e-324\n", "alignment.transition_length"),
    ('[alignment]\ncant_ramp = "cubic"\n', "alignment.cant_ramp"),
    (CUSTOM + 'elements = [{type = "arc", length = 5}]\n', "alignment.elements[0]"),
    (
        CUSTOM + 'elements = [{type = "tangent", length = 5}, {type = "tangnt", length = 5}]\n',
        "alignment.elements[1].type",
    ),
    (CUSTOM + 'elements = [{type = "tangent", length = 1e9}]\n', "alignment.elements[0].length"),
    (
        CUSTOM + 'elements = [{type = "tangent", length = 50}]\n'
        'slope_changes = [{station = "x", grade_percent = 1}]\n',
        "alignment.slope_changes[0].station",
    ),
    (
        CUSTOM + 'elements = [{type = "tangent", length = 50}]\n'
        "slope_changes = [{station = 10, grade_percent = 1, radius = 1e300}]\n",
        "alignment.slope_changes[0].radius",
    ),
    (CUSTOM, "alignment.elements"),
    ("[irregularity]\nharmonics = 100000\n", "irregularity.harmonics"),
    ("[irregularity]\nharmonics = 0\n", "irregularity.harmonics"),
    ("[irregularity]\ndx = 5e-324\n", "irregularity.dx"),
    ("[irregularity]\ndx = 1e-6\n", "irregularity.dx"),
    ("[irregularity]\ndx = 1\n", "irregularity.dx"),
    ("[irregularity]\ntaper_length = 0\n", "irregularity.taper_length"),
    ("[irregularity]\nseed = -1\n", "irregularity.seed"),
    ('[irregularity.guide]\npsd = "rough"\n', "irregularity.guide.psd"),
    ("[irregularity.running]\nscale = 1e308\n", "irregularity.running.scale"),
    ("[irregularity.running]\nindependent = 2\n", "irregularity.running.independent"),
    ("[irregularity.running]\nwavelength_min = 1e-300\n", "irregularity.running.wavelength_min"),
    ("[irregularity.running]\nwavelength_max = 1e300\n", "irregularity.running.wavelength_max"),
    ('[irregularity.running]\nunit = "mm2"\n', "irregularity.running.unit"),
    ('[irregularity.running]\npsd = "table"\ntable = [[1, 1e-6]]\n', "irregularity.running"),
    (
        '[irregularity.running]\npsd = "table"\ntable = [[1, 2], [3]]\n',
        "irregularity.running.table",
    ),
    (
        '[irregularity.running]\npsd = "table"\ntable = [[1, 1e300], [2, 1e-6]]\n',
        "irregularity.running.table[0][1]",
    ),
    ("[solver\ndt = 1e-4\n", "scenario"),  # TOML syntax
    ("speed = 3\n", "speed"),  # unknown section
    ("train = 5\n", "train"),
    ("[train]\nspeed_kmh = 40\nspeed_kmh = 50\n", "scenario"),  # duplicate key
    ("# " + "x" * (2 << 20) + "\n", "scenario"),  # 2 MB
]


@pytest.mark.parametrize(("text", "field"), TOML_CASES, ids=[f for _, f in TOML_CASES])
def test_toml_corpus_is_refused_in_one_line_naming_the_field(
    tmp_path: Path, text: str, field: str
) -> None:
    f = tmp_path / "bad.toml"
    f.write_text(text)
    t0 = time.monotonic()
    with pytest.raises(ValueError) as err:
        monorail.Scenario.from_toml(f)
    assert time.monotonic() - t0 < REFUSE_S
    assert_one_line_naming(str(err.value), field)


def test_a_huge_value_is_echoed_cut_short() -> None:
    with pytest.raises(ValueError) as err:
        monorail.Scenario.default().replace(train={"load_case": "x" * 5_000_000})
    assert_one_line_naming(str(err.value), "train.load_case")
    with pytest.raises(ValueError) as err:
        monorail.Scenario.default().replace(train={"speed_kmh": "x" * 5_000_000})
    assert_one_line_naming(str(err.value), "train.speed_kmh")


def test_a_non_toml_preset_file_is_not_echoed(tmp_path: Path) -> None:
    p = tmp_path / "notes.toml"
    p.write_text("password = hunter2 and more\nsecret line two\n")
    with pytest.raises(ValueError) as err:
        monorail.Scenario.default().replace(train={"preset_file": str(p)})
    assert_one_line_naming(str(err.value), "train.preset_file")
    assert "hunter2" not in str(err.value) and "secret" not in str(err.value)


def test_a_partial_surface_table_keeps_its_own_surface_defaults() -> None:
    s = monorail.Scenario.default().replace(irregularity={"guide": {"scale": 2.0}})
    assert s["irregularity"]["guide"]["psd"] == "guide"
    assert s["irregularity"]["guide"]["scale"] == 2.0
    d = monorail.Scenario.from_dict({"irregularity": {"stabilizing": {"enabled": True}}})
    assert (
        d["irregularity"]["stabilizing"]
        == monorail.Scenario.default()["irregularity"]["stabilizing"]
    )


# --- Python API corpus: (call, the field the error must name) -----------------------------


def _fifo(tmp_path: Path) -> Path:
    p = tmp_path / "fifo.toml"
    os.mkfifo(p)
    return p


def _binary(tmp_path: Path) -> Path:
    p = tmp_path / "binary.toml"
    p.write_bytes(bytes(range(256)) * 4)
    return p


def _nested(depth: int) -> dict:
    """A dict nested `depth` levels deep: {"a": {"a": ...}}."""
    top: dict = {}
    cur = top
    for _ in range(depth):
        cur["a"] = {}
        cur = cur["a"]
    return top


def _preset(tmp_path: Path, old: str, new: str) -> str:
    text = monorail.preset_text("train", "chongqing-line2")
    assert old in text
    p = tmp_path / "train.toml"
    p.write_text(text.replace(old, new, 1))
    return str(p)


DEFAULT = monorail.Scenario.default
ALIGNMENT = track.Alignment.compound
NAN = float("nan")
API_CASES: list[tuple[str, Callable[[Path], Any], str]] = [
    ("speed nan", lambda _: monorail.Scenario.from_dict({"train": {"speed_kmh": NAN}}), "train"),
    (
        "speed inf (numpy)",
        lambda _: monorail.Scenario.from_dict({"train": {"speed_kmh": np.float64("inf")}}),
        "train.speed_kmh",
    ),
    (
        "n_spans numpy int",
        lambda _: monorail.Scenario.from_dict({"route": {"n_spans": np.int64(0)}}),
        "route.n_spans",
    ),
    ("dt object", lambda _: DEFAULT().replace(solver={"dt": object()}), "solver.dt"),
    ("section list", lambda _: monorail.Scenario.from_dict({"solver": []}), "solver"),
    ("section int", lambda _: DEFAULT().replace(solver=5), "solver"),
    ("unknown section", lambda _: DEFAULT().replace(colour={}), "colour"),
    ("key int", lambda _: monorail.Scenario.from_dict({1: {}}), "scenario"),
    ("not a dict", lambda _: monorail.Scenario.from_dict([1, 2]), "scenario"),
    ("gravity 0", lambda _: DEFAULT().replace(solver={"gravity": 0.0}), "solver.gravity"),
    ("gravity nan", lambda _: DEFAULT().replace(solver={"gravity": NAN}), "solver.gravity"),
    ("t_end short", lambda _: DEFAULT().replace(solver={"t_end": 0.02}), "solver.t_end"),
    ("span 1e308", lambda _: DEFAULT().replace(route={"span_length": 1e308}), "route.span_length"),
    ("dx denormal", lambda _: DEFAULT().replace(irregularity={"dx": 5e-324}), "irregularity.dx"),
    (
        "table of 2e5 rows",
        lambda _: DEFAULT().replace(
            irregularity={"running": {"table": [[1.0 + 1e-6 * i, 1e-6] for i in range(200_000)]}}
        ),
        "irregularity.running.table",
    ),
    ("nested 1e5 deep", lambda _: DEFAULT().replace(solver=_nested(100_000)), "solver.a"),
    ("key of 1e5 chars", lambda _: DEFAULT().replace(**{"x" * 100_000: {}}), "xxx"),
    (
        "straight with cant",
        lambda _: DEFAULT().replace(alignment={"kind": "straight", "cant_percent": 10.0}),
        "alignment.cant_percent",
    ),
    (
        "preset bogie roll inertia 1e-6",
        lambda p: DEFAULT().replace(
            train={"preset_file": _preset(p, "roll_inertia = 2300.0", "roll_inertia = 1e-6")}
        ),
        "train.MCF.bogie.roll_inertia",
    ),
    (
        "preset car body mass 1e-3",
        lambda p: DEFAULT().replace(
            train={"preset_file": _preset(p, "mass = 20600.0", "mass = 1e-3")}
        ),
        "train.MCF.car_body.mass",
    ),
    (
        "preset running damping 1e12",
        lambda p: DEFAULT().replace(
            train={"preset_file": _preset(p, "radial_damping = 3.5e3", "radial_damping = 1e12")}
        ),
        "train.MCF.running_tire.radial_damping",
    ),
    (
        "preset empty formation",
        lambda p: DEFAULT().replace(
            train={
                "preset_file": _preset(
                    p, 'formation = ["MCF", "M1", "M2", "M3", "M4", "MCR"]', "formation = []"
                )
            }
        ),
        "train.formation",
    ),
    (
        "elements not a list",
        lambda _: DEFAULT().replace(alignment={"kind": "custom", "elements": 3}),
        "alignment.elements",
    ),
    (
        "preset mass 1e300",
        lambda p: DEFAULT().replace(
            train={"preset_file": _preset(p, "mass = 4000.0", "mass = 1e300")}
        ),
        "train.MCF.bogie.mass",
    ),
    (
        "preset height 1e300",
        lambda p: DEFAULT().replace(
            train={"preset_file": _preset(p, "\ncg_height = 1.90", "\ncg_height = 1e300")}
        ),
        "train.MCF.car_body.cg_height",
    ),
    ("toml /dev/zero", lambda _: monorail.Scenario.from_toml("/dev/zero"), "scenario"),
    ("toml directory", lambda p: monorail.Scenario.from_toml(p), "scenario"),
    ("toml fifo", lambda p: monorail.Scenario.from_toml(_fifo(p)), "scenario"),
    ("toml binary", lambda p: monorail.Scenario.from_toml(_binary(p)), "scenario"),
    ("toml missing", lambda p: monorail.Scenario.from_toml(p / "none.toml"), "scenario"),
    (
        "sperling 2-D",
        lambda _: monorail.sperling(np.zeros((3, 4000)), 1000.0, "vertical"),
        "acceleration",
    ),
    (
        "sperling complex",
        lambda _: monorail.sperling(np.zeros(4000) + 1j, 1000.0, "vertical"),
        "acceleration",
    ),
    (
        "sperling scalar",
        lambda _: monorail.sperling_segments(1.0, 1000.0, "vertical"),
        "acceleration",
    ),
    (
        "sperling strings",
        lambda _: monorail.sperling(np.array(["a"] * 4000), 1000.0, "vertical"),
        "acceleration",
    ),
    (
        "sperling tiny rate",  # 1e-300 would print 300 digits
        lambda _: monorail.sperling(np.zeros(4000), 1e-300, "vertical"),
        "band",
    ),
    (
        "tire force 2-D",
        lambda _: monorail.evaluation.tire_indices(np.ones((2, 5)), 1.0),
        "force",
    ),
    (
        "lowpass complex",
        lambda _: monorail.evaluation.lowpass(np.ones(100) * 1j, 100.0, 10.0),
        "signal",
    ),
    (
        "amplification 2-D",
        lambda _: monorail.evaluation.dynamic_amplification(np.ones((2, 2)), np.ones(4)),
        "response",
    ),
    ("psd complex", lambda _: track.psd("running")(1j), "omega"),
    ("psd nan", lambda _: track.psd("running")([1.0, NAN]), "omega"),
    ("psd band denormal", lambda _: track.psd("running", wavelength_min=5e-324), "wavelength_min"),
    ("psd table one row", lambda _: track.psd_table([1.0], [1e-6]), "psd.table"),
    ("curvature nan", lambda _: ALIGNMENT().curvature([NAN]), "s"),
    ("cant nan scalar", lambda _: ALIGNMENT().cant(NAN), "s"),
    ("plan far", lambda _: ALIGNMENT().plan([1e300]), "s"),
    ("lead tangent 1e9", lambda _: ALIGNMENT(lead_tangent=1e9), "alignment.lead_tangent"),
    ("offset_d 1e308", lambda _: ALIGNMENT(offset_d=1e308), "alignment.offset_d"),
    ("compound gravity nan", lambda _: ALIGNMENT(gravity=NAN), "gravity"),
    ("synthesis samples", lambda _: track.irregularity("running", 1e6, 1e-3, 1), "dx"),
    (
        "synthesis work",
        lambda _: track.irregularity("running", 4000.0, 0.05, 1, harmonics=10**6),
        "harmonics",
    ),
]


@pytest.mark.parametrize(
    ("call", "field"), [c[1:] for c in API_CASES], ids=[c[0] for c in API_CASES]
)
def test_python_api_corpus_is_refused_in_one_line_naming_the_field(
    tmp_path: Path, call: Callable[[Path], Any], field: str
) -> None:
    t0 = time.monotonic()
    with pytest.raises(ValueError) as err:
        call(tmp_path)
    assert time.monotonic() - t0 < REFUSE_S
    assert_one_line_naming(str(err.value), field)


def test_the_explicit_stability_limit_names_solver_dt() -> None:
    # At 2 km/h the tire creep sets Zhai's limit near 9.5e-4 s (docs/user-guide.md).
    s = DEFAULT().replace(
        train={"cars": 1, "speed_kmh": 2.0},
        irregularity={"enabled": False},
        solver={"dt": 5e-3, "output_rate": 200.0, "t_end": 1.0},
    )
    t0 = time.monotonic()
    with pytest.raises(ValueError) as err:
        monorail.simulate(s)
    assert time.monotonic() - t0 < REFUSE_S  # before the first step
    assert_one_line_naming(str(err.value), "solver.dt")
    assert "stability limit" in str(err.value)


def test_scalars_in_give_scalars_out() -> None:
    p = track.psd("running")
    g = p(1.0)
    assert isinstance(g, float) and g == p([1.0])[0]
    a = ALIGNMENT()
    k = a.curvature(120.0)
    assert isinstance(k, float) and k == pytest.approx(0.01)
    assert a.grade(np.array([[0.0, 1.0]])).shape == (1, 2)


# --- CLI corpus: exit 2, one line naming the field, nothing run, nothing written ----------


def _cli_cases(tmp: Path) -> list[tuple[list[str], str]]:
    """Build the CLI cases' files under ``tmp``; return (arguments, field)."""

    def toml(name: str, text: str) -> str:
        p = tmp / f"{name}.toml"
        p.write_text(text)
        return str(p)

    results = tmp / "results"
    results.mkdir()
    (results / "indices.json").write_text("{}")
    (tmp / "real").mkdir()
    (tmp / "link").symlink_to(tmp / "real")
    (tmp / "file").write_text("x")
    (tmp / "dir.toml").mkdir()
    os.mkfifo(tmp / "fifo.toml")
    (tmp / "latin1.toml").write_bytes("# caf\xe9\n".encode("latin-1"))
    preset = tmp / "preset.toml"
    preset.write_text("top secret = [\n")
    short = toml("short", "[train]\ncars = 1\n[solver]\nt_end = 0.5\n")
    cases: list[tuple[list[str], str]] = [
        ([toml("dt", "[solver]\ndt = 1e-12\n")], "solver.dt"),
        (
            [toml("tend", "[solver]\ndt = 1e-4\nt_end = 1e300\noutput_rate = 10000\n")],
            "solver.t_end",
        ),
        ([toml("harm", "[irregularity]\nharmonics = 100000\n")], "irregularity.harmonics"),
        ([toml("lead", "[alignment]\nlead_tangent = 1e9\n")], "alignment.lead_tangent"),
        ([toml("gravity", "[solver]\ngravity = 0\n")], "solver.gravity"),
        ([toml("syntax", "[solver\n")], "scenario"),
        ([toml("unknown", "[solver]\ncolour = 1\n")], "solver.colour"),
        ([toml("zero", '[train]\npreset_file = "/dev/zero"\n')], "train.preset_file"),
        ([toml("fifo_preset", f'[train]\npreset_file = "{tmp}/fifo.toml"\n')], "train.preset_file"),
        ([toml("preset", f'[train]\npreset_file = "{preset}"\n')], "train.preset_file"),
        ([str(tmp / "none.toml")], "scenario"),
        ([str(tmp / "dir.toml")], "scenario"),
        ([str(tmp / "fifo.toml")], "scenario"),
        (["/dev/zero"], "scenario"),
        ([str(tmp / "latin1.toml")], "scenario"),
        ([short, "--out", str(results)], "--out"),  # existing results, no --force
        ([short, "--out", str(tmp / "link")], "--out"),  # a symlink
        ([short, "--out", str(tmp / "file")], "--out"),  # not a directory
        ([short, "--out", str(tmp / "file" / "sub")], "--out"),  # under a file
    ]
    if os.geteuid() != 0:  # root may write anywhere
        ro = tmp / "readonly"
        ro.mkdir(mode=0o500)
        cases.append(([short, "--out", str(ro / "out")], "--out"))
    return cases


def test_cli_corpus_exits_2_before_the_run_in_one_line(tmp_path: Path) -> None:
    cases = _cli_cases(tmp_path)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    t0 = time.monotonic()
    # All at once: each is an interpreter start and a refusal, so they overlap well.
    procs = [
        subprocess.Popen(
            [sys.executable, "-m", "monorail", "run", "--quiet", *args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for args, _ in cases
    ]
    for (args, field), p in zip(cases, procs, strict=True):
        out, err = p.communicate(timeout=120)
        assert time.monotonic() - t0 < CLI_REFUSE_S, args
        assert p.returncode == 2, (args, err)
        assert out == "", (args, out)  # refused before the run: no summary
        line = err.strip()
        assert line.startswith("monorail: error: "), (args, err)
        assert_one_line_naming(line.removeprefix("monorail: error: "), field)
        assert "secret" not in err
    assert sorted(p.name for p in tmp_path.rglob("*")) == before  # nothing written


def test_out_is_replaced_only_with_force_atomically_and_without_following_links(
    tmp_path: Path,
) -> None:
    scenario = tmp_path / "short.toml"
    scenario.write_text("[train]\ncars = 1\n[route]\nn_spans = 1\n[solver]\nt_end = 0.5\n")
    out = tmp_path / "out"
    run = [sys.executable, "-m", "monorail", "run", str(scenario), "--quiet", "--out", str(out)]
    p = subprocess.run(run, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    first = json.loads((out / "indices.json").read_text())
    first.pop("provenance", None)  # holds the time it was made
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    (out / "indices.json").unlink()
    (out / "indices.json").symlink_to(victim)
    p = subprocess.run(run, capture_output=True, text=True, timeout=300)
    assert p.returncode == 2 and "--force" in p.stderr, p.stderr
    p = subprocess.run([*run, "--force"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert victim.read_text() == "keep me"  # the link was replaced, not written through
    assert not (out / "indices.json").is_symlink()
    again = json.loads((out / "indices.json").read_text())
    again.pop("provenance", None)
    assert again == first  # same seed: the same indices
    assert not [f for f in os.listdir(out) if f.endswith(".tmp")]


# --- interrupts --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("args", "flag"),
    [
        (["mc", "--samples", "0"], "--samples"),
        (["mc", "--workers", "0"], "--workers"),
        (["mc", "--seed", "-1"], "--seed"),
        (["sweep", "default", "alignment.radius", "100", "--samples", "0"], "--samples"),
        (["reproduce", "--samples", "0"], "--samples"),
    ],
)
def test_study_commands_name_the_flag_the_user_typed(tmp_path: Path, args, flag) -> None:
    p = subprocess.run(
        [sys.executable, "-m", "monorail", *args, "--quiet", "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert p.returncode == 2 and p.stdout == "", (args, p.stderr)
    assert p.stderr.startswith(f"monorail: error: {flag}: must be "), p.stderr
    assert not (tmp_path / "o").exists()


# Imports first, then "ready", then the CLI: the test knows when the command itself starts.
# SIGINT gets Python's usual handler: a shell that starts the tests in the background hands
# its children SIGINT ignored, and Python then installs no KeyboardInterrupt handler.
DRIVER = textwrap.dedent(
    """
    import signal, sys
    import monorail.cli
    signal.signal(signal.SIGINT, signal.default_int_handler)
    print("ready", flush=True)
    sys.exit(monorail.cli.main(sys.argv[1:]))
    """
)


def _interrupt(tmp_path: Path, scenario: str, delay: float) -> None:
    """SIGINT a CLI run `delay` s after it started; assert exit 130 within 1 s, no files."""
    f = tmp_path / "long.toml"
    f.write_text(scenario)
    out = tmp_path / "out"
    p = subprocess.Popen(
        [sys.executable, "-c", DRIVER, "run", str(f), "--quiet", "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert p.stdout is not None
        assert p.stdout.readline().strip() == "ready"
        time.sleep(delay)
        assert p.poll() is None, "finished before the interrupt: make the case longer"
        t0 = time.monotonic()
        p.send_signal(signal.SIGINT)
        p.wait(timeout=30)
        elapsed = time.monotonic() - t0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    err = p.stderr.read() if p.stderr else ""
    assert p.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err, err
    # The core asks every 50 ms (synthesis) or 100 ms (run); 1 s includes the interpreter's
    # exit on a loaded machine.
    assert elapsed < 1.0, elapsed
    assert not out.exists()  # nothing written, not even a partial file


def test_sigint_during_the_irregularity_synthesis_exits_130_within_a_second(
    tmp_path: Path,
) -> None:
    # 70000 harmonics on the default run's ~8400-sample grid, three surfaces: 1.8e9
    # evaluations, several seconds of synthesis; 0.5 s after start it is synthesizing
    # (validation takes milliseconds).
    _interrupt(tmp_path, "[irregularity]\nharmonics = 70000\n", 0.5)


def test_sigint_during_a_run_exits_130_within_a_second(tmp_path: Path) -> None:
    # Irregularities off (no synthesis), 600 s simulated: minutes of run; interrupted 1.5 s in.
    _interrupt(tmp_path, "[irregularity]\nenabled = false\n[solver]\nt_end = 600\n", 1.5)


def test_a_progress_callback_is_asked_at_least_every_tenth_of_a_second() -> None:
    # 1 % of this run (5e5 of its 5e7 steps) is many seconds of work: the calls come from
    # the time-based checks.
    s = DEFAULT().replace(
        train={"cars": 1},
        route={"n_spans": 1},
        irregularity={"enabled": False},
        solver={"t_end": 1000.0, "dt": 2e-5, "output_rate": 100.0},
    )
    stamps: list[float] = []

    def progress(fraction: float) -> None:
        stamps.append(time.monotonic())
        if len(stamps) >= 15:
            raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        monorail.simulate(s, progress=progress)
    gaps = np.diff(stamps[1:])  # after the first call (set-up before it)
    # Asked every 0.1 s of work; 0.2 s (the bound required) leaves room for the callback.
    assert gaps.max() < 0.2, gaps


# --- fuzz --------------------------------------------------------------------------------

# Random mutations of the default scenario, as TOML text and as Python dicts, for a fixed
# time budget from a fixed seed: every input is accepted or refused with a one-line
# ValueError naming a field; nothing else (no panic, no other exception, no hang). Half the
# accepted ones are run, shortened, through to their indices.
FUZZ_SECONDS = 10.0
FUZZ = textwrap.dedent(
    r"""
    import copy, json, math, random, re, sys, time
    import monorail
    from monorail import _native

    BUDGET, SEED = float(sys.argv[1]), int(sys.argv[2])
    rng = random.Random(SEED)
    base = monorail.Scenario.default().to_dict()
    FIELD = re.compile(r"^[A-Za-z_][\w-]*(?:\.[\w-]+|\[\d+\])*: ")
    POOL = [0, 1, -1, 2, 7, 80, 81, 1000, 10**6, 2**63 - 1, -2**63, 0.5, -0.0, 2.5, 0.007,
            1e-300, 5e-324,
            1e308, -1e308, math.nan, math.inf, -math.inf, "", "x", "table", "custom",
            "x" * 300, True, False, [], [1, 2], [[1, 1e-6], [2, 1e-7]], {}, {"a": 1},
            [{"type": "arc", "length": 5, "radius": 100}], [{"station": 1}]]

    def toml_value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, float):
            return "nan" if v != v else ("inf" if v == math.inf else
                                         "-inf" if v == -math.inf else repr(v))
        if isinstance(v, int):
            return str(v)
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(toml_value(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + "}"
        raise TypeError(type(v))

    def to_toml(d):
        lines, tables = [], []
        for k, v in d.items():
            if isinstance(v, dict):
                tables.append((k, v))
            elif v is not None:
                lines.append(f"{k} = {toml_value(v)}")
        for name, t in tables:
            lines.append(f"[{name}]")
            sub = []
            for k, v in t.items():
                if isinstance(v, dict) and name == "irregularity":
                    sub.append((k, v))
                elif v is not None:
                    lines.append(f"{k} = {toml_value(v)}")
            for k, v in sub:
                lines.append(f"[{name}.{k}]")
                lines += [f"{kk} = {toml_value(vv)}" for kk, vv in v.items() if vv is not None]
        return "\n".join(lines) + "\n"

    def paths(d, prefix=()):
        for k, v in d.items():
            yield prefix + (k,)
            if isinstance(v, dict):
                yield from paths(v, prefix + (k,))

    def mutate(d):
        d = json.loads(json.dumps(d))
        for _ in range(rng.randint(1, 3)):
            path = rng.choice(list(paths(d)))
            parent = d
            for k in path[:-1]:
                parent = parent[k]
            r = rng.random()
            if r < 0.75:
                parent[path[-1]] = copy.deepcopy(rng.choice(POOL))
            elif r < 0.9:
                parent.pop(path[-1], None)
            elif isinstance(parent, dict):
                parent["extra_" + str(rng.randint(0, 9))] = 1
        return d

    cases = accepted = runs = 0
    failures, slowest = [], 0.0
    t_start = time.monotonic()
    while time.monotonic() - t_start < BUDGET:
        d = mutate(base)
        as_text = rng.random() < 0.6
        text = None
        if as_text:
            text = to_toml(d)
            if rng.random() < 0.2:  # garble the text itself
                i = rng.randrange(len(text))
                text = text[:i] + rng.choice(["", "[", "]", "=", '"', "\n", "x"]) + text[i + 1:]
        t0 = time.monotonic()
        try:
            if as_text:
                s = monorail.Scenario(json.loads(_native.scenario_from_toml(text)))
            else:
                s = monorail.Scenario.from_dict(d)
            s.alignment().curvature([0.0, 50.0])
            accepted += 1
        except ValueError as e:
            m = str(e)
            if "\n" in m or len(m) > 1000 or not FIELD.match(m):
                failures.append(("message", m[:300], (text or repr(d))[:300]))
            s = None
        except BaseException as e:
            failures.append((type(e).__name__, str(e)[:300], (text or repr(d))[:300]))
            s = None
        slowest = max(slowest, time.monotonic() - t0)
        cases += 1
        if s is None or rng.random() < 0.5:
            continue
        ir = s["irregularity"]
        dt = s["solver"]["dt"] or 1e-3
        if dt < 2e-5 or (ir["enabled"] and ir["harmonics"] > 20000):
            continue  # allowed, but too long a run for this budget
        # Accepted: run it, shortened (one car, one span, 0.2 s), to the indices. A refusal
        # is still a one-line ValueError; a numerical failure would be an input error the
        # validation missed, so it counts as a failure too.
        try:
            short = s.replace(train={"cars": 1}, route={"n_spans": 1}, solver={"t_end": 0.2})
        except ValueError:
            continue
        try:
            result = monorail.simulate(short)
        except ValueError as e:
            m = str(e)
            if "\n" in m or len(m) > 1000 or not FIELD.match(m):
                failures.append(("run message", m[:300], repr(short.to_dict())[:300]))
            continue
        except BaseException as e:
            what = "run " + type(e).__name__
            failures.append((what, str(e)[:300], repr(short.to_dict())[:300]))
            continue
        # What the run's evaluation needs was validated before it: a run that finished
        # gives its default indices, never an error found only after the work.
        try:
            result.indices()
            runs += 1
        except BaseException as e:
            what = "indices after the run: " + type(e).__name__
            failures.append((what, str(e)[:300], repr(short.to_dict())[:300]))
    print(json.dumps({"cases": cases, "accepted": accepted, "runs": runs,
                      "failures": failures[:5], "n_failures": len(failures),
                      "slowest": slowest}))
    """
)


def test_fuzzed_scenarios_are_accepted_or_refused_in_one_line_never_anything_else() -> None:
    p = subprocess.run(
        [sys.executable, "-c", FUZZ, str(FUZZ_SECONDS), "20261215"],
        capture_output=True,
        text=True,
        timeout=FUZZ_SECONDS + 60,  # a hang fails here
    )
    assert p.returncode == 0, p.stderr[-2000:]
    assert "panicked" not in p.stderr and "Traceback" not in p.stderr, p.stderr[-2000:]
    report = json.loads(p.stdout)
    assert report["n_failures"] == 0, report["failures"]
    # Validation is milliseconds: a case taking a second did work it should have refused.
    assert report["slowest"] < 1.0, report
    # Enough cases to mean something, both outcomes seen, and some accepted ones run.
    assert report["cases"] > 200 and 0 < report["accepted"] < report["cases"], report
    assert report["runs"] > 10, report


# --- determinism -------------------------------------------------------------------------


def test_the_same_scenario_and_seed_give_bitwise_identical_output() -> None:
    s = DEFAULT().replace(train={"cars": 1}, route={"n_spans": 2}, solver={"t_end": 0.5})
    a, b = monorail.simulate(s), monorail.simulate(s)
    assert np.array_equal(a.t, b.t)
    for name in a.channels:
        assert np.array_equal(a.channel(name), b.channel(name)), name
