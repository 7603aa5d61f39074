"""The scenario's table of fields: one validation per scenario, and the docs made from it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import monorail
from monorail import _native
from monorail.template import FIELD_DOCS

DOCS = Path(__file__).resolve().parents[1] / "docs" / "scenario.md"
SECTIONS = (
    "train",
    "route",
    "alignment",
    "irregularity",
    "irregularity.<surface>",
    "solver",
    "output",
    "wind",
)


def small() -> monorail.Scenario:
    return monorail.Scenario.default().replace(
        train={"cars": 1},
        route={"n_spans": 2},
        alignment={"kind": "straight"},
        solver={"t_end": 0.2},
    )


def test_a_scenario_is_validated_once_and_a_run_validates_nothing_again() -> None:
    before = _native._validations()
    scenario = small()  # default() and replace(): two scenarios made
    assert _native._validations() - before == 2
    before = _native._validations()
    monorail.simulate(scenario)
    monorail.vehicle_modes(scenario)
    scenario.alignment()
    scenario.to_toml()
    assert _native._validations() == before


def test_a_toml_file_is_validated_once(tmp_path) -> None:
    f = tmp_path / "s.toml"
    f.write_text("[train]\nspeed_kmh = 60\n")
    before = _native._validations()
    s = monorail.Scenario.from_toml(f)
    assert _native._validations() - before == 1
    assert s["train"]["speed_kmh"] == 60.0


def tables(text: str) -> list[str]:
    return [m.group(0) for m in re.finditer(r"^\| field \|.*\n(?:\|.*\n)*", text, re.M)]


def test_the_docs_field_tables_are_the_cores_table() -> None:
    found = tables(DOCS.read_text(encoding="utf-8"))
    assert len(found) == len(SECTIONS)
    for table, section in zip(found, SECTIONS, strict=True):
        assert table == _native.field_table(section), section


@pytest.mark.parametrize(
    ("section", "field", "outside", "inside"),
    [("route", "approach", -1.0, 0.0), ("route", "exit", 1.5e5, 0.0)],
)
def test_the_template_documents_the_range_the_core_enforces(
    section: str, field: str, outside: float, inside: float
) -> None:
    # The comment of `monorail init` states [0, 1e5] m, the range validation refuses outside.
    assert FIELD_DOCS[section][field].endswith(", m, [0, 1e5]"), FIELD_DOCS[section][field]
    with pytest.raises(ValueError, match=rf"^{section}\.{field}: must be in \[0, 1e5\] \(m\)"):
        monorail.Scenario.default().replace(**{section: {field: outside}})
    monorail.Scenario.default().replace(**{section: {field: inside}})


def test_a_scenario_pickles_and_copies_as_its_dict() -> None:
    import copy
    import pickle

    s = small()
    for other in (pickle.loads(pickle.dumps(s)), copy.deepcopy(s), copy.copy(s)):
        assert other == s and other.to_toml() == s.to_toml()
