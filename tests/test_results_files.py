"""A result as labelled arrays and as a NetCDF file: the channels themselves, named."""

from __future__ import annotations

import numpy as np
import pytest

import monorail
from monorail.results import files

xr = pytest.importorskip("xarray")
h5py = pytest.importorskip("h5py")


@pytest.fixture(scope="module")
def run() -> monorail.Result:
    # One car over two spans with every optional group; 5 s at 1 kHz is 5001 samples, more
    # than one 4096-sample chunk, so the file has a full and a padded edge chunk.
    s = monorail.Scenario.default().replace(
        train={"cars": 1},
        route={"n_spans": 2},
        solver={"t_end": 5.0},
        output={"channels": ["displacement", "roll", "suspension_force"]},
    )
    return monorail.simulate(s)


def test_to_xarray_holds_the_channels_with_their_dims_and_units(run) -> None:
    r = run
    ds = r.to_xarray()
    places = {"cg": "car_body", "over_bogie1": "car_body.over_bogie1"}
    places["over_bogie2"] = "car_body.over_bogie2"
    checked = set()

    def same(values: np.ndarray, channel: str, var: str) -> None:
        assert np.array_equal(values, r.channel(channel)), (var, channel)
        assert ds[var].attrs["units"] == r.units[channel], (var, channel)
        checked.add(channel)

    for d in ("vertical", "lateral"):
        var = f"car_body_acceleration_{d}"
        assert ds[var].dims == ("car", "position", "time")
        for car in r.cars:
            for pos, place in places.items():
                same(
                    ds[var].sel(car=car, position=pos).values,
                    f"{car}.{place}.acceleration.{d}",
                    var,
                )
    assert ds["tire_force"].dims == ("tire", "time")
    assert list(ds["tire"].values) == r.tires
    for tire in r.tires:
        same(ds["tire_force"].sel(tire=tire).values, f"{tire}.force", "tire_force")
    for what in ("deflection", "acceleration", "static_deflection", "lateral_deflection"):
        for s in r.spans:
            var = f"midspan_{what}"
            assert ds[var].dims == ("span", "time")
            same(ds[var].sel(span=s).values, f"span{s}.midspan.{what}", var)
    for s in r.spans:
        same(
            ds["midspan_torsion"].sel(span=s).values, f"span{s}.midspan.torsion", "midspan_torsion"
        )
    groups = {
        "body_lateral_displacement": "displacement.lateral",
        "body_bounce_displacement": "displacement.bounce",
        "body_pitch": "displacement.pitch",
        "body_yaw": "displacement.yaw",
        "body_roll": "roll.relative",
        "body_roll_total": "roll.total",
    }
    for var, suffix in groups.items():
        assert ds[var].dims == ("body", "time")
        for body in ds["body"].values:
            same(ds[var].sel(body=body).values, f"{body}.{suffix}", var)
    assert ds["suspension_force"].dims == ("connection", "direction", "time")
    for c in ds["connection"].values:
        for d in ("along", "lateral", "vertical"):
            channel = f"{c}.force.{d}"
            same(
                ds["suspension_force"].sel(connection=c, direction=d).values,
                channel,
                "suspension_force",
            )
    # Every recorded channel is somewhere in the dataset.
    assert checked == set(r.channels)
    # Time and the stations, as the record's own methods give them (bitwise).
    assert np.array_equal(ds["time"].values, r.t) and ds["time"].attrs["units"] == "s"
    assert np.array_equal(ds["station"].values, r.station())
    for car in r.cars:
        assert np.array_equal(ds["car_station"].sel(car=car).values, r.car_station(car))
    for tire in r.tires:
        assert np.array_equal(ds["tire_station"].sel(tire=tire).values, r.tire_station(tire))
        assert ds["tire_static_force"].sel(tire=tire) == r.static_tire_forces[tire]
    assert ds["tire_station"].attrs["units"] == "m"
    assert ds.attrs["sample_rate"] == r.sample_rate and ds.attrs["speed"] == r.speed


@pytest.mark.parametrize(
    "rows",
    [
        [[0, 2, 4], [6, 8, 10]],  # regular grid
        [[5, 3, 1], [6, 4, 2]],  # negative stride
        [7],
        [3, 0, 9, 1],  # irregular: gathered
        [[1, 1], [2, 2]],  # repeated rows
    ],
)
def test_the_row_views_are_the_rows(rows) -> None:
    data = np.arange(12 * 5, dtype=float).reshape(12, 5)
    index = np.array(rows, dtype=np.intp)
    got = files._rows(data, index)
    assert np.array_equal(got, data[index])  # NumPy's fancy indexing, the reference
    assert not got.flags.writeable  # a view must not write through to the record


def reference_encoding(ds, float32: bool) -> dict:
    """The encoding to_netcdf documents: every array along time but time and the front
    station chunked by 4096 samples, zlib level 4 with the shuffle, float32 if asked."""
    n = ds.sizes["time"]
    enc = {}
    for name, var in {**ds.data_vars, **ds.coords}.items():
        if "time" not in var.dims or name in ("time", "station"):
            continue
        e = {"zlib": True, "complevel": 4, "shuffle": True}
        e["chunksizes"] = tuple(min(n, 4096) if d == "time" else ds.sizes[d] for d in var.dims)
        if float32:
            e["dtype"] = "float32"
        enc[name] = e
    return enc


def layout(path) -> dict:
    """Every HDF5 dataset's shape, type, chunks, filters, fill value and attributes."""
    found = {}

    def visit(name, obj) -> None:
        if isinstance(obj, h5py.Dataset):
            attrs = {
                k: repr(v)
                for k, v in obj.attrs.items()
                if k not in ("DIMENSION_LIST", "REFERENCE_LIST")  # object references
            }
            found[name] = (
                obj.shape,
                str(obj.dtype),
                obj.chunks,
                obj.compression,
                obj.compression_opts,
                obj.shuffle,
                repr(obj.fillvalue),
                attrs,
            )

    with h5py.File(path) as f:
        found["/"] = {k: repr(v) for k, v in f.attrs.items() if k != "_NCProperties"}
        f.visititems(visit)
    return found


@pytest.mark.parametrize("float32", [True, False])
def test_the_netcdf_file_is_what_xarray_writes_of_to_xarray(run, tmp_path, float32) -> None:
    # The file is written from the record's arrays directly; xarray writing to_xarray() with
    # the documented encoding is the reference: the same variables, values, attributes,
    # chunks and filters.
    r = run
    p = tmp_path / "direct.nc"
    r.to_netcdf(p, float32=float32)
    ds = r.to_xarray()
    ref = tmp_path / "xarray.nc"
    ds.to_netcdf(ref, engine="h5netcdf", encoding=reference_encoding(ds, float32))
    assert layout(p) == layout(ref)
    # The first chunk of every chunked variable is stored byte for byte as HDF5's own
    # shuffle and deflate filters store it (the edge chunk's padding is HDF5's to choose).
    with h5py.File(p) as a, h5py.File(ref) as b:
        chunked = [k for k in a if a[k].chunks]
        assert chunked
        for k in chunked:
            first = (0,) * a[k].ndim
            assert a[k].id.read_direct_chunk(first) == b[k].id.read_direct_chunk(first), k
    with xr.open_dataset(p) as a, xr.open_dataset(ref) as b:
        xr.testing.assert_identical(a.load(), b.load())
        if float32:
            # The stored values are the channels rounded to single precision, nothing else.
            got = a["tire_force"].sel(tire=r.tires[0]).values
            assert np.array_equal(got, r.channel(f"{r.tires[0]}.force").astype(np.float32))
        else:
            xr.testing.assert_identical(a.load(), ds)
