"""Results of a simulation: named time series as NumPy arrays, the paper's indices, xarray."""

from __future__ import annotations

import json
import textwrap
import tomllib
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from monorail import _checks, _native, evaluation

if TYPE_CHECKING:
    import xarray

    from monorail.scenario import Scenario

__all__ = ["ContactEvent", "Result"]

FloatArray = npt.NDArray[np.float64]

# Mid-span channels: name, unit, long name.
_MIDSPAN = (
    ("deflection", "m", "mid-span deflection, positive downward"),
    ("acceleration", "m/s^2", "mid-span acceleration, positive downward"),
    ("static_deflection", "m", "quasi-static mid-span deflection"),
    ("lateral_deflection", "m", "mid-span lateral deflection of the shear centre, positive left"),
    ("torsion", "rad", "mid-span roll about the beam axis, positive up on the left"),
)
# Optional per-body channels: variable, channel suffix, unit, long name.
_DISPLACEMENT = (
    ("body_lateral_displacement", "displacement.lateral", "m", "lateral, from the rest pose"),
    ("body_bounce_displacement", "displacement.bounce", "m", "bounce, from the rest pose"),
    ("body_pitch", "displacement.pitch", "rad", "pitch, from the rest pose"),
    ("body_yaw", "displacement.yaw", "rad", "yaw, from the rest pose"),
)
_ROLL = (
    ("body_roll", "roll.relative", "rad", "roll from the rest pose (the cant), positive left up"),
    ("body_roll_total", "roll.total", "rad", "roll in total, cant included, positive left up"),
)


def _netcdf_engine() -> str:
    """Return the installed NetCDF-4 engine of xarray (h5netcdf preferred)."""
    import importlib.util

    for engine, module in (("h5netcdf", "h5netcdf"), ("netcdf4", "netCDF4")):
        if importlib.util.find_spec(module) is not None:
            return engine
    raise ImportError("to_netcdf: needs h5netcdf (pip install h5netcdf) or netCDF4")


# Rows of the summary table: label, per-car index key, unit, format ("kN": shown in kN).
_SUMMARY_ROWS = tuple(
    [
        row
        for d, sym in (("vertical", "z"), ("lateral", "y"))
        for row in (
            (f"{d} acceleration max", f"{d}_acceleration_max", "m/s^2", "{:.3f}"),
            (f"{d} acceleration RMS", f"{d}_acceleration_rms", "m/s^2", "{:.3f}"),
            (
                f"{d} acceleration over bogies max",
                f"{d}_acceleration_over_bogies_max",
                "m/s^2",
                "{:.3f}",
            ),
            (
                f"{d} acceleration over bogies RMS",
                f"{d}_acceleration_over_bogies_rms",
                "m/s^2",
                "{:.3f}",
            ),
            (f"Sperling W_{sym}", f"sperling_{d}", "-", "{:.2f}"),
            (f"Sperling grade {d}", f"sperling_{d}_grade", "grade", "{}"),
        )
    ]
    + [
        ("ISO 2631 vertical Wk RMS", "iso2631_vertical_wk", "m/s^2", "{:.3f}"),
        ("ISO 2631 lateral Wd RMS", "iso2631_lateral_wd", "m/s^2", "{:.3f}"),
        ("running tire force max", "running_tire_force_max", "kN", "{:.1f}"),
        ("running tire force min", "running_tire_force_min", "kN", "{:.1f}"),
        ("running tire dynamic load factor", "running_tire_dynamic_load_factor", "-", "{:.3f}"),
        ("running tire unloading max", "running_tire_unloading_max", "-", "{:.3f}"),
        ("guide wheel force max", "guide_wheel_force_max", "kN", "{:.1f}"),
        ("guide wheel force min", "guide_wheel_force_min", "kN", "{:.1f}"),
        ("stabilizing wheel force max", "stabilizing_wheel_force_max", "kN", "{:.1f}"),
        ("stabilizing wheel force min", "stabilizing_wheel_force_min", "kN", "{:.1f}"),
        ("contact loss events", "contact_loss_events", "count", "{:d}"),
    ]
)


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
        section's roll about the beam axis, rad, positive raising the left side); with the
        ``[output]`` groups also ``"MCF.bogie1.displacement.bounce"``,
        ``"MCF.car_body.roll.total"``, ``"MCF.bogie1.air_spring.left.force.vertical"``
        (docs/scenario.md, ``[output]``).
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
    tire_offsets : dict of str to (float, float)
        Per tire: its bogie's centre ahead of its car body's centre and the tire ahead of its
        bogie's centre, measured along the car (m).
    speed : float
        Running speed (m/s).
    scenario : Scenario or None
        The scenario that produced the result.
    created : str
        When the result was made (UTC, ISO 8601), for its provenance.
    """

    def __init__(self, record: _native.Record, scenario: Scenario | None = None) -> None:
        #: The core's record, which computes the indices and tire stations in place.
        self._record = record
        self.t: FloatArray = record.t
        self.channels: list[str] = list(record.channels)
        self.units: dict[str, str] = dict(zip(self.channels, record.units, strict=True))
        self.data: FloatArray = record.data
        self.events: list[ContactEvent] = [ContactEvent(*e) for e in record.events]
        self.static_tire_forces: dict[str, float] = dict(record.static_tire_forces)
        self.car_offsets: dict[str, float] = dict(record.car_offsets)
        self.front_station: float = float(record.front_station)  # m, at t = 0
        self.tire_offsets: dict[str, tuple[float, float]] = {
            name: (float(bogie), float(tire)) for name, bogie, tire in record.tire_offsets
        }
        self.speed: float = float(record.speed)
        self._sample_rate: float | None = record.sample_rate
        #: The integration step of the run (s): ``solver.dt``, or the automatic step.
        self.step: float = float(record.step)
        #: Per span, the upper frequency (Hz) of the band a deck's acceleration is judged in:
        #: max(30 Hz, 1.5 f1, f3) of its vertical bending (EN 1990 Annex A2).
        self.deck_band: list[float] = [float(f) for f in record.deck_band]
        self.scenario = scenario
        self.created: str = datetime.now(UTC).isoformat(timespec="seconds")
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
        """Recorded samples per second (Hz).

        The core's rate, ``1 / (dt * k)`` for the integer recording interval ``k`` (exactly
        ``solver.output_rate`` when that is what ``k`` gives); for a record without it, the
        mean spacing of :attr:`t`.
        """
        if self._sample_rate is not None:
            return float(self._sample_rate)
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

    def station(self) -> FloatArray:
        """Station (m) of the train's front at every sample."""
        return self.front_station + self.speed * np.asarray(self.t)

    def car_station(self, car: str) -> FloatArray:
        """Station (m) of a car body's centre at every sample."""
        return self.front_station + self.car_offsets[car] + self.speed * self.t

    def tire_station(self, tire: str) -> FloatArray:
        """Station (m) of a tire's contact point at every sample.

        As the core places it: the bogie's offset from its car body's centre and the tire's
        from its bogie are measured along the car, so on a grade ``G`` each is shortened by
        ``cos(atan G)`` (stations are horizontal arc lengths).
        """
        if tire not in self.tire_offsets:
            raise KeyError(tire)
        return self._record.tire_station(tire)

    # ------------------------------------------------------------- provenance
    def provenance(self) -> dict[str, Any]:
        """Return what made this result: package version, scenario (TOML), seed and date.

        ``step`` is the time step the run used and ``t_end`` the time of its last recorded
        sample (s): the scenario may leave both to their automatic defaults.
        """
        from monorail import __version__

        scenario = self.scenario
        return {
            "software": "monorail",
            "version": __version__,
            "created": self.created,
            "seed": None if scenario is None else int(scenario["irregularity"]["seed"]),
            "step": self.step,
            "t_end": float(self.t[-1]) if len(self.t) else 0.0,
            "scenario_toml": "" if scenario is None else scenario.to_toml(),
        }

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
        segment : float
            Sperling segment length (s), in [0.001, 1e4], long enough to resolve the band
            (see :func:`monorail.sperling_segments`).
        band : (float, float)
            Sperling band (Hz), ``0.1 <= low < high <= 1000`` and below half the record's
            sample rate.
        method : {"fft", "filter"}
            Sperling method.
        lowpass_hz : float, optional
            Low-pass the car-body accelerations at this cut-off (Hz) before their peaks and
            RMS (the Sperling and ISO indices always use the unfiltered signals): at least
            0.1 Hz and below half the record's sample rate.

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
            (any tire of the car lost contact), ``contact_loss_events`` and
            ``contact_loss_tires`` (the tires that lost contact). Beam, per span and
            overall: mid-span ``deflection_max``, ``acceleration_max`` and
            ``dynamic_amplification`` (peak deflection over the peak quasi-static deflection
            under the static tire loads); per span ``fully_crossed`` (every running tire has
            crossed it by the end), and overall the amplification only over those spans
            (listed in ``dynamic_amplification_spans``; None when there are none): a span the
            train only began to cross has not yet seen its peak response. ``provenance``:
            see :meth:`provenance`.
        """
        fs = self.sample_rate
        # Checked here, naming the argument: the core refuses NaN, zero and the band above
        # the Nyquist frequency, but not a cut-off of 5e-324 Hz or a band of 1e-300 Hz.
        segment = evaluation._segment(segment)
        band = evaluation._band(band, fs)
        method = _checks.text(method, "method", evaluation._METHODS)
        if lowpass_hz is not None:
            lowpass_hz = evaluation._cutoff(lowpass_hz, "lowpass_hz", fs)
        computed = self._record.indices(segment, tuple(band), method, lowpass_hz)
        cars, beam = computed["cars"], computed["beam"]
        return {
            "provenance": self.provenance(),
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

    def header(self) -> str:
        """Return what was run, in three lines: train and speed, route and line, solver.

        The radius is the smallest one the train's front met (``straight`` when none) and the
        grades the lowest and highest it met, sampled every 0.5 m.
        """
        rate = f"{self.sample_rate:g} Hz recorded"
        span_t = f"{self.t[-1] - self.t[0]:.2f} s" if len(self.t) else "0 s"
        if self.scenario is None:
            return f"{len(self.cars)} cars at {3.6 * self.speed:.1f} km/h; {span_t}, {rate}"
        sc = self.scenario
        train, route, solver = sc["train"], sc["route"], sc["solver"]
        from monorail import preset_text

        beam = tomllib.loads(preset_text("beam", route["beam"]))
        length = route["span_length"] or beam["span_length"]
        end = float(self.station()[-1]) if len(self.t) else 0.0
        st = np.arange(0.0, max(end, 0.0) + 0.5, 0.5)
        alignment = sc.alignment()
        kappa = float(np.max(np.abs(alignment.curvature(st))))
        radius = "straight" if kappa == 0.0 else f"min radius {1 / kappa:.0f} m"
        grade = 100 * alignment.grade(st)
        return "\n".join(
            [
                f"train: {len(self.cars)} cars of {train['preset']} ({train['load_case']}) at "
                f"{train['speed_kmh']:g} km/h",
                f"line: {sc['alignment']['kind']}, {radius}, grade {grade.min():+.2f} % to "
                f"{grade.max():+.2f} %; {route['n_spans']} x {length:g} m {route['theory']} "
                f"spans ({route['beam']})",
                f"solver: {solver['integrator']}, dt = {self.step:g} s, {span_t} simulated, {rate}",
            ]
        )

    def summary(self, **kwargs: Any) -> str:
        """Return the run's header and every scalar index as a table, with units.

        Arguments as :meth:`indices`. One row per per-car index of :meth:`indices` (the
        per-segment lists aside), the tires that lost contact by car, and the beam's mid-span
        peaks with the dynamic amplification over the spans the train fully crossed.
        """
        ind = self.indices(**kwargs)
        cars = list(ind["cars"])
        width = max(len(f"{r[0]} ({r[2]})") for r in _SUMMARY_ROWS) + 2
        col = max(11, max(len(c) for c in cars) + 2)  # "excellent" and a gap
        lines = [self.header(), ""]
        lines.append(f"{'index (unit)':<{width}}" + "".join(f"{c:>{col}}" for c in cars))
        for label, key, unit, fmt in _SUMMARY_ROWS:
            cells = []
            for c in cars:
                v = ind["cars"][c][key]
                cells.append(fmt.format(v / 1e3 if unit == "kN" else v))
            lines.append(f"{f'{label} ({unit})':<{width}}" + "".join(f"{x:>{col}}" for x in cells))
        lost = [e for e in self.events if e.lost]
        for c in cars:
            tires = ind["cars"][c]["contact_loss_tires"]
            if tires:
                counts = ", ".join(
                    f"{t[len(c) + 1 :]} ({sum(e.tire == t for e in lost)}x)" for t in tires
                )
                lines += textwrap.wrap(
                    f"contact lost on {c}: {counts}", width=100, subsequent_indent="    "
                )
        if not lost:
            lines.append("contact lost: no tire")
        b = ind["beam"]
        if b.get("deflection_max") is not None:
            bands = {v["acceleration_band_hz"] for v in b["spans"].values()}
            band = (
                f" (deck band, <= {max(bands):.0f} Hz)"
                if None not in bands and len(bands) == 1
                else ""
            )
            lines.append(
                f"beam mid-span, all {len(b['spans'])} spans: deflection max "
                f"{1e3 * b['deflection_max']:.3f} mm, acceleration max{band} "
                f"{b['acceleration_max']:.3f} m/s^2"
            )
            crossed = b["dynamic_amplification_spans"]
            if b["dynamic_amplification"] is None:
                lines.append("beam dynamic amplification (-): none, no span fully crossed")
            else:
                which = (
                    f"spans {crossed[0]}-{crossed[-1]}"
                    if crossed == list(range(crossed[0], crossed[-1] + 1))
                    else "spans " + ", ".join(map(str, crossed))
                )
                lines.append(
                    f"beam dynamic amplification (-): {b['dynamic_amplification']:.3f}, the "
                    f"largest over the {len(crossed)} spans the train fully crossed ({which})"
                )
        st = ind["settings"]
        lines.append(
            f"(Sperling: {st['sperling_method']} method, {st['sperling_segment_s']} s segments, "
            f"{st['sperling_band_hz'][0]}-{st['sperling_band_hz'][1]} Hz; "
            f"{len(self.t)} samples at {st['sample_rate_hz']:g} Hz)"
        )
        return "\n".join(lines)

    # ----------------------------------------------------------------- xarray
    def to_xarray(self) -> xarray.Dataset:
        """Return the time series as an ``xarray.Dataset`` (float64, in memory).

        Dimensions ``time`` (s), ``car``, ``position`` (car-body point: ``cg``,
        ``over_bogie1``, ``over_bogie2``), ``tire`` and ``span``, and with the optional
        ``[output]`` groups ``body`` (every car body and bogie) and ``connection`` (every
        suspension connection) with ``direction`` (``along``, ``lateral``, ``vertical``).
        Every variable carries its unit in ``attrs["units"]``. Stations (m) next to time:
        ``station`` (the train's front), ``car_station`` (each car body's centre) and
        ``tire_station`` (each tire), so ``ds.tire_force.sel(tire=name).plot(x="tire_station")``
        plots against the line. The tire coordinate has ``tire_car``, ``tire_kind`` and the
        static force; the attributes hold the provenance (:meth:`provenance`), the scenario
        as TOML and JSON, and the contact events as JSON.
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

        data_vars: dict[str, Any] = {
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
        }
        for what, unit, long_name in _MIDSPAN:
            data_vars[f"midspan_{what}"] = (
                ("span", "time"),
                stack([f"span{s}.midspan.{what}" for s in spans]),
                {"units": unit, "long_name": long_name},
            )
        t = np.asarray(self.t)
        coords: dict[str, Any] = {
            "time": ("time", t, {"units": "s"}),
            "station": ("time", self.station(), {"units": "m", "long_name": "front station"}),
            "car": ("car", np.array(cars, dtype=str)),
            "car_offset": ("car", np.array([self.car_offsets[c] for c in cars]), {"units": "m"}),
            "car_station": (
                ("car", "time"),
                np.array([self.car_station(c) for c in cars]).reshape(len(cars), len(t)),
                {"units": "m", "long_name": "station of the car body's centre"},
            ),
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
        if tires and self.tire_offsets:
            coords["tire_station"] = (
                ("tire", "time"),
                np.array([self.tire_station(n) for n in tires]).reshape(len(tires), len(t)),
                {"units": "m", "long_name": "station of the tire's contact point"},
            )
        suffix = ".displacement.lateral"
        bodies = [c[: -len(suffix)] for c in self.channels if c.endswith(suffix)]
        rolls = [c[: -len(".roll.total")] for c in self.channels if c.endswith(".roll.total")]
        for body_names, group in ((bodies, _DISPLACEMENT), (rolls, _ROLL)):
            if not body_names:
                continue
            if "body" in coords and list(coords["body"][1]) != body_names:
                raise ValueError("to_xarray: the displacement and roll channels differ in bodies")
            coords["body"] = ("body", np.array(body_names, dtype=str))
            for var, suffix, unit, long_name in group:
                data_vars[var] = (
                    ("body", "time"),
                    stack([f"{b}.{suffix}" for b in body_names]),
                    {"units": unit, "long_name": long_name},
                )
        connections = [
            c[: -len(".force.along")] for c in self.channels if c.endswith(".force.along")
        ]
        if connections:
            directions = ("along", "lateral", "vertical")
            coords["connection"] = ("connection", np.array(connections, dtype=str))
            coords["direction"] = ("direction", np.array(directions, dtype=str))
            data_vars["suspension_force"] = (
                ("connection", "direction", "time"),
                np.stack([stack([f"{c}.force.{d}" for d in directions]) for c in connections]),
                {
                    "units": "N",
                    "long_name": "dynamic suspension force on the bogie (static part removed), "
                    "in the bogie's frame rolled by the cant",
                },
            )
        prov = self.provenance()
        attrs = {
            "title": "monorail simulation",
            "software": prov["software"],
            "version": prov["version"],
            "created": prov["created"],
            "seed": -1 if prov["seed"] is None else prov["seed"],
            "step": prov["step"],
            "step_units": "s",
            "t_end": prov["t_end"],
            "t_end_units": "s",
            "scenario_toml": prov["scenario_toml"],
            "scenario_json": self.scenario.to_json() if self.scenario is not None else "",
            "sample_rate": self.sample_rate,
            "sample_rate_units": "Hz",
            "speed": self.speed,
            "speed_units": "m/s",
            "front_station": self.front_station,
            "events_json": json.dumps([e.__dict__ for e in self.events]),
        }
        return xr.Dataset(data_vars=data_vars, coords=coords, attrs=attrs)

    def to_netcdf(self, path: str | Path, float32: bool = True, complevel: int = 4) -> None:
        """Write :meth:`to_xarray` to a compressed NetCDF-4 file.

        Every array along time is chunked by time (4096 samples) and deflate-compressed with
        the byte shuffle. With ``float32`` (the default) the recorded channels and the tire and
        car stations are stored in single precision, a relative rounding of 6e-8 (0.03 mm
        on a 500 m station), far below the model's accuracy; time, the front station and
        the per-tire and per-car constants stay float64. Needs ``h5netcdf`` (or ``netCDF4``).
        The file is written atomically: ``path`` never holds a partial file.
        """
        ds = self.to_xarray()
        n = ds.sizes["time"]
        encoding: dict[str, dict[str, Any]] = {}
        for name, var in {**ds.data_vars, **ds.coords}.items():
            if "time" not in var.dims or name in ("time", "station"):
                continue
            enc: dict[str, Any] = {
                "zlib": True,
                "complevel": complevel,
                "shuffle": True,
                "chunksizes": tuple(min(n, 4096) if d == "time" else ds.sizes[d] for d in var.dims),
            }
            if float32:
                enc["dtype"] = "float32"
            encoding[str(name)] = enc
        # Made in memory, then written atomically (a temporary file in the same directory,
        # renamed into place when complete): ``path`` never holds a partial file, and a full
        # disk is an OSError naming it, not an HDF5 failure on a half-written file.
        from monorail._files import write_netcdf

        write_netcdf(Path(path), ds, engine=_netcdf_engine(), encoding=encoding)

    def __repr__(self) -> str:
        return f"Result({len(self.channels)} channels x {len(self.t)} samples)"


def __dir__() -> list[str]:
    """Return the module's names for ``dir()``: the public API and underscored names only."""
    return sorted({*__all__, *(n for n in globals() if n.startswith("_"))})
