"""Argument checks of the public Python API: types and shapes, one message format.

Every refusal is a :class:`ValueError` of one line, ``name: must be <allowed>, got <value>``,
the same form the core's messages take (``"finite and > 0, in [0.01, 1e5] (m)"``), so that
an argument checked here and one checked in the core read alike. Physical ranges are the
core's: it checks them and words their messages; here a value is only made something the
core can take (a float, an int that fits, a contiguous array).

- :func:`real` -- a real scalar (not bool, not complex, not a string), its range the core's;
- :func:`number` -- a real scalar in a range given here (a limit the core does not know);
- :func:`integer` -- an integer in a range, checked as a Python int (no overflow);
- :func:`array` -- a real array (not bool, complex, object or strings) of a given dimension,
  finite and in a range everywhere;
- :func:`elementwise` -- a function of a frequency-like argument: scalar in, float out; array
  in, array of the same shape out (as NumPy's ufuncs);
- :func:`text` -- a string option (its value is checked by whoever knows the choices);
- :func:`boolean` -- a flag.
"""

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]

#: Longest echo of a bad value (characters): a 5 MB string is not printed back.
_ECHO = 80


def echo(value: Any) -> str:
    """Return ``repr(value)`` cut to 80 characters (with ``...`` when cut).

    An integer too long to write (Python refuses more than 4300 digits) is shown by its size.
    """
    if isinstance(value, int) and value.bit_length() > 256:
        return f"an integer of {value.bit_length()} bits"
    try:
        text = repr(value)
    except ValueError:  # a container of such integers
        return f"a {type(value).__name__} too large to show"
    return text if len(text) <= _ECHO else text[: _ECHO - 3] + "..."


def fmt(x: float) -> str:
    """Return a bound as the docs write it: ``0.1``, ``200``, ``1e4``, ``1e-4``, ``2.5e-5``."""
    x = float(x)
    if x == 0 or 1e-3 <= abs(x) < 1e4:
        return str(int(x)) if x.is_integer() else f"{x:.6g}"
    mantissa, _, exponent = f"{x:.5e}".partition("e")
    return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"


def allowed(
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> str:
    """Return the text of a range: ``finite and > 0, in [0.1, 1000] (m)``.

    The sign comes first (``> 0`` for a positive range, ``>= 0`` for one from 0), then the
    interval when it has an upper bound or a lower bound other than 0, then the unit.
    """
    head = "finite"
    if high is None and low is not None and low != 0:  # a lower bound alone
        head += f" and {'>' if low_open else '>='} {fmt(low)}"
    elif low is not None and (low > 0 or (low == 0 and low_open)):
        head += " and > 0"
    elif low == 0:
        head += " and >= 0"
    if high is not None and low is not None:
        interval = f"{'(' if low_open else '['}{fmt(low)}, {fmt(high)}{')' if high_open else ']'}"
        head += f", in {interval}"
    elif high is not None:
        head += f" and {'<' if high_open else '<='} {fmt(high)}"
    return f"{head} ({unit})" if unit else head


def _inside(
    x: FloatArray | float,
    low: float | None,
    high: float | None,
    low_open: bool,
    high_open: bool,
) -> Any:
    """Return where ``x`` is finite and within the range (an array of bools, or a bool)."""
    ok = np.isfinite(x)
    if low is not None:
        ok &= (x > low) if low_open else (x >= low)
    if high is not None:
        ok &= (x < high) if high_open else (x <= high)
    return ok


def is_number(value: Any) -> bool:
    """Return whether ``value`` is a real number (not a bool; a 0-d real array counts)."""
    if isinstance(value, bool | np.bool_):
        return False
    if isinstance(value, int | float | np.integer | np.floating):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"


def real(value: Any, name: str) -> float:
    """Return ``value`` as a float after checking it is a real number.

    Bools, complex numbers, strings, None and arrays of more than one value are refused (a
    0-d NumPy array is a number). NaN and infinities pass: the core refuses them with the
    argument's range.
    """
    if not is_number(value):
        what = "a real number" if isinstance(value, complex | np.complexfloating) else "a number"
        raise ValueError(f"{name}: must be {what}, got {echo(value)}")
    try:
        return float(value)
    except OverflowError:  # an int beyond the float range
        raise ValueError(f"{name}: must be a number within the float range, got {value}") from None


def number(
    value: Any,
    name: str,
    low: float | None = None,
    high: float | None = None,
    *,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> float:
    """Return ``value`` as a float after checking it is a finite real number in the range.

    Bools, complex numbers, strings, None and arrays of more than one value are refused (a
    0-d NumPy array is a number); so are NaN, infinities and values outside
    ``[low, high]`` (open ends with ``low_open`` / ``high_open``; None: unbounded).
    """
    text = allowed(low, high, low_open=low_open, high_open=high_open, unit=unit)
    if not is_number(value):
        what = "a real number" if isinstance(value, complex | np.complexfloating) else "a number"
        raise ValueError(f"{name}: must be {what}, {text}, got {echo(value)}")
    try:
        x = float(value)
    except OverflowError:  # an int beyond the float range
        raise ValueError(f"{name}: must be {text}, got {value}") from None
    if not _inside(x, low, high, low_open, high_open):
        got = value if isinstance(value, int | np.integer) else x
        raise ValueError(f"{name}: must be {text}, got {got}")
    return x


def integer(value: Any, name: str, low: int, high: int) -> int:
    """Return ``value`` as an int after checking it is an integer in ``[low, high]``.

    Compared as a Python int, so ``2**64`` is refused as out of range, not as an overflow;
    bools and floats (even integral ones) are refused.
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, int | np.integer):
        raise ValueError(f"{name}: must be an integer in [{low}, {high}], got {echo(value)}")
    if not low <= int(value) <= high:
        raise ValueError(f"{name}: must be an integer in [{low}, {high}], got {echo(int(value))}")
    return int(value)


def text(value: Any, name: str, choices: Sequence[str]) -> str:
    """Return ``value`` after checking it is a string; the choices are named if it is not.

    Which strings are accepted is checked where they are parsed (the core), with the same
    list; here only a number or None given for a name is refused.
    """
    if not isinstance(value, str):
        listed = ", ".join(f'"{c}"' for c in choices)
        raise ValueError(f"{name}: must be one of {listed}, got {echo(value)}")
    return value


def array(
    value: Any,
    name: str,
    *,
    ndim: int | None = 1,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
    min_size: int = 0,
) -> FloatArray:
    """Return ``value`` as a contiguous float array after checking it.

    Refused, naming ``name``: what is not an array of real numbers (bool, complex, object or
    string dtypes, ragged lists), an array of another dimension than ``ndim`` (None: any), fewer
    than ``min_size`` values, and any value that is NaN, infinite or outside the range (the
    message gives the first such value and its index).

    A record is one channel over time: a 2-D array would be flattened into one meaningless
    signal and a complex one would lose its imaginary part; a boolean array is a mask, not a
    measurement.
    """
    try:
        a = np.asarray(value)
    except (TypeError, ValueError):  # ragged nesting
        raise ValueError(f"{name}: must be an array of real numbers, got {echo(value)}") from None
    kind = a.dtype.kind
    if kind == "c":
        raise ValueError(f"{name}: must be real, got a complex array")
    if kind == "b":
        raise ValueError(f"{name}: must be real numbers, got a boolean array")
    if kind not in "iuf":
        raise ValueError(f"{name}: must be real numbers, got dtype {a.dtype}")
    if ndim is not None and a.ndim != ndim:
        what = "a scalar" if ndim == 0 else f"a {ndim}-D array"
        raise ValueError(f"{name}: must be {what}, got shape {a.shape}")
    if a.size < min_size:
        raise ValueError(f"{name}: must be at least {min_size} samples long, got {a.size}")
    a = np.asarray(a, dtype=float, order="C")  # (ascontiguousarray would make 0-d 1-D)
    ok = _inside(a, low, high, low_open, high_open)
    if not ok.all():
        flat = int(np.flatnonzero(~ok.ravel())[0])
        where = tuple(int(i) for i in np.unravel_index(flat, a.shape)) if a.ndim > 1 else flat
        text = allowed(low, high, low_open=low_open, high_open=high_open, unit=unit)
        bad = a.ravel()[flat]
        if a.ndim == 0:
            raise ValueError(f"{name}: must be {text}, got {bad}")
        raise ValueError(f"{name}: must be {text} everywhere, got {bad} at index {where}")
    return a


def elementwise(
    f: Callable[[list[float]], Any],
    value: Any,
    name: str,
    *,
    low: float | None = 0.0,
    high: float | None = None,
    low_open: bool = False,
    unit: str = "",
) -> FloatArray | float:
    """Return ``f`` (a function of a list of floats) at ``value``, after :func:`array`'s checks.

    Scalar in (a Python or NumPy number, or a 0-d array), Python float out; an array in, a
    float array of the same shape out (as NumPy's ufuncs). By default the range is ``>= 0``
    (a frequency: finite and not negative).
    """
    a = array(value, name, ndim=None, low=low, high=high, low_open=low_open, unit=unit)
    out = np.asarray(f(a.ravel().tolist()), dtype=float)
    return float(out[0]) if a.ndim == 0 else out.reshape(a.shape)


def boolean(value: Any, name: str) -> bool:
    """Return ``value`` after checking it is a bool (``True``/``False`` or a NumPy bool)."""
    if not isinstance(value, bool | np.bool_):
        raise ValueError(f"{name}: must be True or False, got {echo(value)}")
    return bool(value)
