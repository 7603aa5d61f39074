"""Results of a simulation: named time series as NumPy arrays, the paper's indices, xarray."""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from monorail import evaluation

if TYPE_CHECKING:
    import xarray

    from monorail.scenario import Scenario

__all__ = ["ContactEvent", "Result"]

FloatArray = npt.NDArray[np.float64]

# Tire kinds in channel names, and the index keys they report under.
_KINDS = {"running": "running_tire", "guide": "guide_wheel", "stabilizing": "stabilizing_wheel"}


@dataclass(frozen=True)
class ContactEvent:
    """A tire losing (``lost=True``) or regaining contact at time ``t`` (s)."""

    t: float
    tire: str
    lost: bool


class Result:
    """Recorded time series of one run.

    Attributes
    ----------
    t : ndarray
        Sample times (s).
    channels : list of str
        Channel names, dotted paths starting with the car or span, e.g.
        ``"MCF.car_body.acceleration.vertical"``, ``"MCF.bogie1.guide.front_left.force"``,
        ``"span3.midspan.deflection"`` (deflection and its acceleration positive downward;
        ``.lateral_deflection`` of the shear centre positive to the left, m; ``.torsion``, the
        section's roll about the beam axis, rad, positive raising the left side).
    units : dict of str to str
        SI unit of every channel.
    data : ndarray
        All channels, shape ``(len(channels), len(t))``.
    events : list of ContactEvent
        Every loss and regain of tire contact.
    static_tire_forces : dict of str to float
        Static radial force of every tire (N), by tire name (``"MCF.bogie1.running.front_left"``).
    car_offsets : dict of str to float
        Station of each car body's centre relative to the train's front (m, <= 0).
    speed : float
        Running speed (m/s).
    scenario : Scenario or None
        The scenario that produced the result.
    """

    def __init__(self, raw: dict[str, Any], scenario: Scenario | None = None) -> None:
        self.t: FloatArray = raw["t"]
        self.channels: list[str] = list(raw["channels"])
        self.units: dict[str, str] = dict(zip(self.channels, raw["units"], strict=True))
        self.data: FloatArray = raw["data"]
        self.events: list[ContactEvent] = [ContactEvent(*e) for e in raw["events"]]
        self.static_tire_forces: dict[str, float] = dict(raw.get("static_tire_forces", {}))
        self.car_offsets: dict[str, float] = dict(raw.get("car_offsets", {}))
        self.front_station: float = float(raw.get("front_station", 0.0))
        self.speed: float = float(raw.get("speed", 0.0))
        self.scenario = scenario
        self._index = {name: i for i, name in enumerate(self.channels)}

    # ----------------------------------------------------------------- access
    def channel(self, name: str) -> FloatArray:
        """Return the samples of one channel (a read-only view into :attr:`data`)."""
        try:
            row = self.data[self._index[name]]
        except KeyError:
            close = [c for c in self.channels if name.split(".")[0] in c][:5]
            raise KeyError(f"no channel {name!r}; e.g. {close or self.channels[:5]}") from None
        view = row.view()
        view.flags.writeable = False
        return view

    @property
    def sample_rate(self) -> float:
        """Recorded samples per second (Hz)."""
        if len(self.t) < 2:
            raise ValueError("sample_rate: needs at least 2 samples")
        return float((len(self.t) - 1) / (self.t[-1] - self.t[0]))

    @property
    def cars(self) -> list[str]:
        """Car names, front to back."""
        return list(self.car_offsets)

    @property
    def tires(self) -> list[str]:
        """Tire names, in the train's order."""
        return [c[: -len(".force")] for c in self.channels if c.endswith(".force")]

    @property
    def spans(self) -> list[int]:
        """Span numbers (1-based)."""
        return sorted({int(c.split(".")[0][4:]) for c in self.channels if c.startswith("span")})

    def car_station(self, car: str) -> FloatArray:
        """Station (m) of a car body's centre at every sample."""
        return self.front_station + self.car_offsets[car] + self.speed * self.t

    # ---------------------------------------------------------------- indices
    def indices(
        self,
        segment: float = 5.0,
        band: tuple[float, float] = (0.5, 40.0),
        method: str = "fft",
        lowpass_hz: float | None = None,
    ) -> dict[str, Any]:
        """Return the paper's evaluation indices, SI units (m/s^2, N, m).

        Parameters
        ----------
        segment, band, method
            Sperling settings (see :func:`monorail.sperling_segments`).
        lowpass_hz : float, optional
            Low-pass the car-body accelerations at this cut-off (Hz) before their peaks and
            RMS (the Sperling and ISO indices always use the unfiltered signals).

        Returns
        -------
        dict
            ``{"cars": {car: {...}}, "beam": {...}, "events": [...], "settings": {...}}``.
            Per car: ``vertical_acceleration_max``, ``lateral_acceleration_max`` (peak
            magnitudes at the CG), their ``_rms``, the same over the bogie centres
            (``_over_bogies_max``, ``_over_bogies_rms``, the larger of the two points),
            ``sperling_vertical``, ``sperling_lateral`` (maximum
            over segments) with ``_segments`` and ``_grade``, ``iso2631_vertical_wk`` and
            ``iso2631_lateral_wd`` (weighted RMS), ``running_tire_force_max``,
            ``running_tire_dynamic_load_factor`` (max force over static), and
            ``running_tire_unloading_max`` ((static - min) / static), the guide and stabilizing
            wheels' ``_force_max`` and ``_force_min`` (the contact margin), ``contact_loss``
            (any tire of the car lost contact) and ``contact_loss_events``. Beam, per span and
            overall: mid-span ``deflection_max``, ``acceleration_max`` and
            ``dynamic_amplification`` (peak deflection over the peak quasi-static deflection
            under the static tire loads).
        """
        fs = self.sample_rate
        cars: dict[str, dict[str, Any]] = {}
        lost = [e for e in self.events if e.lost]
        for car in self.cars:
            out: dict[str, Any] = {}
            for direction in ("vertical", "lateral"):
                a = np.asarray(self.channel(f"{car}.car_body.acceleration.{direction}"))
                peak, rms = evaluation.acceleration_indices(a, fs, lowpass_hz)
                out[f"{direction}_acceleration_max"] = peak
                out[f"{direction}_acceleration_rms"] = rms
                seg = evaluation.sperling_segments(a, fs, direction, method, segment, band)
                over = [
                    evaluation.acceleration_indices(
                        self.channel(f"{car}.car_body.over_bogie{k}.acceleration.{direction}"),
                        fs,
                        lowpass_hz,
                    )
                    for k in (1, 2)
                ]
                out[f"{direction}_acceleration_over_bogies_max"] = max(p for p, _ in over)
                out[f"{direction}_acceleration_over_bogies_rms"] = max(r for _, r in over)
                out[f"sperling_{direction}"] = float(seg.max())
                out[f"sperling_{direction}_segments"] = seg.tolist()
                out[f"sperling_{direction}_grade"] = evaluation.sperling_grade(seg.max())
            a_v = np.asarray(self.channel(f"{car}.car_body.acceleration.vertical"))
            a_l = np.asarray(self.channel(f"{car}.car_body.acceleration.lateral"))
            out["iso2631_vertical_wk"] = evaluation.iso2631_weighted_rms(a_v, fs, "Wk")
            out["iso2631_lateral_wd"] = evaluation.iso2631_weighted_rms(a_l, fs, "Wd")
            for kind, key in _KINDS.items():
                names = [n for n in self.tires if n.startswith(f"{car}.") and f".{kind}." in n]
                per = [
                    evaluation.tire_indices(self.channel(f"{n}.force"), self.static_tire_forces[n])
                    for n in names
                ]
                out[f"{key}_force_max"] = max(t["max"] for t in per)
                out[f"{key}_force_min"] = min(t["min"] for t in per)
                if kind == "running":
                    out["running_tire_dynamic_load_factor"] = max(
                        t["dynamic_load_factor"] for t in per
                    )
                    out["running_tire_unloading_max"] = max(t["unloading"] for t in per)
            mine = [e for e in lost if e.tire.startswith(f"{car}.")]
            out["contact_loss"] = bool(mine)
            out["contact_loss_events"] = len(mine)
            cars[car] = out
        beam: dict[str, Any] = {"spans": {}}
        for s in self.spans:
            w = np.asarray(self.channel(f"span{s}.midspan.deflection"))
            acc = np.asarray(self.channel(f"span{s}.midspan.acceleration"))
            ws = np.asarray(self.channel(f"span{s}.midspan.static_deflection"))
            beam["spans"][s] = {
                "deflection_max": float(np.max(w)),
                "acceleration_max": float(np.max(np.abs(acc))),
                # None for a span the train has not reached.
                "dynamic_amplification": evaluation.dynamic_amplification(w, ws),
            }
        spans = list(beam["spans"].values())
        if spans:
            beam["deflection_max"] = max(v["deflection_max"] for v in spans)
            beam["acceleration_max"] = max(v["acceleration_max"] for v in spans)
            daf = [v["dynamic_amplification"] for v in spans if v["dynamic_amplification"]]
            beam["dynamic_amplification"] = max(daf) if daf else None
        return {
            "cars": cars,
            "beam": beam,
            "events": [{"t": e.t, "tire": e.tire, "lost": e.lost} for e in self.events],
            "settings": {
                "sperling_method": method,
                "sperling_segment_s": segment,
                "sperling_band_hz": list(band),
                "acceleration_lowpass_hz": lowpass_hz,
                "sample_rate_hz": fs,
            },
        }

    def summary(self, **kwargs: Any) -> str:
        """Return the main indices as a readable table (arguments as :meth:`indices`)."""
        ind = self.indices(**kwargs)
        rows = [
            ("vertical acceleration max", "vertical_acceleration_max", "m/s^2", "{:.3f}"),
            ("lateral acceleration max", "lateral_acceleration_max", "m/s^2", "{:.3f}"),
            ("Sperling W_z", "sperling_vertical", "", "{:.2f}"),
            ("Sperling W_y", "sperling_lateral", "", "{:.2f}"),
            ("running tire force max", "running_tire_force_max", "kN", "{:.1f}"),
            ("running tire unloading max", "running_tire_unloading_max", "", "{:.3f}"),
            ("guide wheel force max", "guide_wheel_force_max", "kN", "{:.1f}"),
            ("guide wheel force min", "guide_wheel_force_min", "kN", "{:.1f}"),
            ("stabilizing wheel force max", "stabilizing_wheel_force_max", "kN", "{:.1f}"),
            ("stabilizing wheel force min", "stabilizing_wheel_force_min", "kN", "{:.1f}"),
            ("contact loss events", "contact_loss_events", "", "{:d}"),
        ]
        cars = list(ind["cars"])
        width = max(len(r[0]) for r in rows) + 8
        col = max(9, max(len(c) for c in cars) + 2, 11)
        lines = [f"{'index':<{width}}" + "".join(f"{c:>{col}}" for c in cars)]
        for label, key, unit, fmt in rows:
            name = f"{label} ({unit})" if unit else label
            cells = []
            for c in cars:
                v = ind["cars"][c][key]
                cells.append(fmt.format(v / 1e3 if unit == "kN" else v))
            lines.append(f"{name:<{width}}" + "".join(f"{x:>{col}}" for x in cells))
        for direction in ("vertical", "lateral"):
            key = f"sperling_{direction}_grade"
            grades = "".join(f"{ind['cars'][c][key]:>{col}}" for c in cars)
            lines.append(f"{f'Sperling grade ({direction})':<{width}}" + grades)
        b = ind["beam"]
        if b.get("dynamic_amplification") is not None:
            lines.append(
                f"beam: mid-span deflection max {1e3 * b['deflection_max']:.3f} mm, "
                f"acceleration max {b['acceleration_max']:.3f} m/s^2, "
                f"dynamic amplification {b['dynamic_amplification']:.3f}"
            )
        s = ind["settings"]
        lines.append(
            f"(Sperling: {s['sperling_method']} method, {s['sperling_segment_s']} s segments, "
            f"{s['sperling_band_hz'][0]}-{s['sperling_band_hz'][1]} Hz; "
            f"{len(self.t)} samples at {s['sample_rate_hz']:.0f} Hz)"
        )
        return "\n".join(lines)

    # ----------------------------------------------------------------- xarray
    def to_xarray(self) -> xarray.Dataset:
        """Return the time series as an ``xarray.Dataset``.

        Dimensions ``time`` (s), ``car``, ``position`` (car-body point: ``cg``,
        ``over_bogie1``, ``over_bogie2``), ``tire`` and ``span``; every variable carries its
        unit in ``attrs["units"]``; the tire coordinate has ``tire_car``, ``tire_kind`` and
        the static force; the scenario is stored as JSON in the dataset's attributes.
        """
        import xarray as xr

        cars, tires, spans = self.cars, self.tires, self.spans

        def stack(names: list[str]) -> FloatArray:
            return np.array([self.channel(n) for n in names]).reshape(len(names), len(self.t))

        places = ("car_body", "car_body.over_bogie1", "car_body.over_bogie2")

        def per_place(direction: str) -> FloatArray:
            return np.stack(
                [stack([f"{c}.{p}.acceleration.{direction}" for p in places]) for c in cars]
            )

        data_vars = {
            "car_body_acceleration_vertical": (
                ("car", "position", "time"),
                per_place("vertical"),
                {"units": "m/s^2", "long_name": "car-body vertical acceleration"},
            ),
            "car_body_acceleration_lateral": (
                ("car", "position", "time"),
                per_place("lateral"),
                {"units": "m/s^2", "long_name": "car-body lateral acceleration felt in the floor"},
            ),
            "tire_force": (
                ("tire", "time"),
                stack([f"{n}.force" for n in tires]),
                {"units": "N", "long_name": "tire radial force"},
            ),
            "midspan_deflection": (
                ("span", "time"),
                stack([f"span{s}.midspan.deflection" for s in spans]),
                {"units": "m", "long_name": "mid-span deflection, positive downward"},
            ),
            "midspan_acceleration": (
                ("span", "time"),
                stack([f"span{s}.midspan.acceleration" for s in spans]),
                {"units": "m/s^2", "long_name": "mid-span acceleration, positive downward"},
            ),
            "midspan_static_deflection": (
                ("span", "time"),
                stack([f"span{s}.midspan.static_deflection" for s in spans]),
                {"units": "m", "long_name": "quasi-static mid-span deflection"},
            ),
            "midspan_lateral_deflection": (
                ("span", "time"),
                stack([f"span{s}.midspan.lateral_deflection" for s in spans]),
                {
                    "units": "m",
                    "long_name": "mid-span lateral deflection of the shear centre, positive left",
                },
            ),
            "midspan_torsion": (
                ("span", "time"),
                stack([f"span{s}.midspan.torsion" for s in spans]),
                {
                    "units": "rad",
                    "long_name": "mid-span roll about the beam axis, positive up on the left",
                },
            ),
        }
        coords = {
            "time": ("time", np.asarray(self.t), {"units": "s"}),
            "car": ("car", np.array(cars, dtype=str)),
            "car_offset": ("car", np.array([self.car_offsets[c] for c in cars]), {"units": "m"}),
            "position": ("position", np.array(["cg", "over_bogie1", "over_bogie2"], dtype=str)),
            "tire": ("tire", np.array(tires, dtype=str)),
            "tire_car": ("tire", np.array([n.split(".")[0] for n in tires], dtype=str)),
            "tire_kind": ("tire", np.array([n.split(".")[2] for n in tires], dtype=str)),
            "tire_static_force": (
                "tire",
                np.array([self.static_tire_forces.get(n, np.nan) for n in tires]),
                {"units": "N"},
            ),
            "span": ("span", np.array(spans, dtype=np.int64)),
        }
        attrs = {
            "title": "monorail simulation",
            "speed": self.speed,
            "speed_units": "m/s",
            "front_station": self.front_station,
            "scenario_json": self.scenario.to_json() if self.scenario is not None else "",
            "events_json": json.dumps([e.__dict__ for e in self.events]),
        }
        return xr.Dataset(data_vars=data_vars, coords=coords, attrs=attrs)

    def to_netcdf(self, path: str | Path) -> None:
        """Write :meth:`to_xarray` to a NetCDF file (NetCDF-3 through SciPy).

        The file is written atomically: to a temporary file in the same directory, renamed
        into place when complete, so ``path`` never holds a partial file.
        """
        from monorail._files import atomic_write

        dataset = self.to_xarray()
        atomic_write(Path(path), lambda tmp: dataset.to_netcdf(tmp, engine="scipy"))

    def __repr__(self) -> str:
        return f"Result({len(self.channels)} channels x {len(self.t)} samples)"
