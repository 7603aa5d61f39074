"""Results of a simulation: named time series as NumPy arrays."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

__all__ = ["ContactEvent", "Result"]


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
        ``"span3.midspan.deflection"`` (deflection and its acceleration positive downward).
    units : dict of str to str
        SI unit of every channel.
    data : ndarray
        All channels, shape ``(len(channels), len(t))``.
    events : list of ContactEvent
        Every loss and regain of tire contact.
    """

    def __init__(self, raw: dict) -> None:
        self.t: npt.NDArray[np.float64] = raw["t"]
        self.channels: list[str] = list(raw["channels"])
        self.units: dict[str, str] = dict(zip(self.channels, raw["units"], strict=True))
        self.data: npt.NDArray[np.float64] = raw["data"]
        self.events: list[ContactEvent] = [ContactEvent(*e) for e in raw["events"]]
        self._index = {name: i for i, name in enumerate(self.channels)}

    def channel(self, name: str) -> npt.NDArray[np.float64]:
        """Return the samples of one channel (a read-only view into :attr:`data`)."""
        try:
            row = self.data[self._index[name]]
        except KeyError:
            close = [c for c in self.channels if name.split(".")[0] in c][:5]
            raise KeyError(f"no channel {name!r}; e.g. {close or self.channels[:5]}") from None
        view = row.view()
        view.flags.writeable = False
        return view

    def __repr__(self) -> str:
        return f"Result({len(self.channels)} channels x {len(self.t)} samples)"
