"""The measurement chain: the sensors and the acquisition that samples them."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from .. import _checks
from ..errors import ModelError
from .acquisition import Acquisition
from .noise import NO_NOISE
from .presets import PRESETS
from .sensors import Sensor


@dataclass(frozen=True)
class MeasurementChain:
    """Sensors and acquisition of one test.

    Parameters
    ----------
    sensors : tuple of Sensor
        The channels, in the order their noise is drawn; names must be unique.
    acquisition : Acquisition
        Sampling rate, record, pre-trigger and ADC resolution.
    processing : {"best", "paper"}
        The processing preset to apply to the record
        (:func:`febeam.measurement.best_processing`, :func:`febeam.measurement.paper_processing`).
    """

    sensors: tuple[Sensor, ...]
    acquisition: Acquisition = Acquisition()
    processing: str = "best"

    def __post_init__(self) -> None:
        sensors = tuple(self.sensors)
        if not sensors:
            raise ModelError("a measurement chain needs at least one sensor")
        for s in sensors:
            if not isinstance(s, Sensor):
                raise ModelError(f"sensors must be Sensor objects, got {s!r}")
        names = [s.name for s in sensors]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ModelError(f"sensor names must be unique, {dup[0]!r} appears {names.count(dup[0])} times")
        if not isinstance(self.acquisition, Acquisition):
            raise ModelError(f"acquisition must be an Acquisition, got {self.acquisition!r}")
        _checks.one_of("processing", self.processing, PRESETS, ModelError)
        object.__setattr__(self, "sensors", sensors)

    def sensor(self, name: str) -> Sensor:
        """The sensor called ``name``.

        Parameters
        ----------
        name : str
            Channel name.
        """
        for s in self.sensors:
            if s.name == name:
                return s
        raise ModelError(f"no sensor named {name!r}; the chain has {', '.join(s.name for s in self.sensors)}")

    def noise_free(self) -> "MeasurementChain":
        """The same chain without sensor noise and ADC range (band limits, resampling and processing kept)."""
        return MeasurementChain(tuple(dataclasses.replace(s, noise=NO_NOISE, full_scale=None) for s in self.sensors),
                                self.acquisition, self.processing)

    def with_force(self) -> "MeasurementChain":
        """This chain, with an ideal force sensor ``"force"`` (the load as simulated) when it has no force sensor."""
        if any(s.quantity == "force" for s in self.sensors):
            return self
        return MeasurementChain(self.sensors + (Sensor("force", "drive", name="force"),), self.acquisition,
                                self.processing)

    def __repr__(self) -> str:
        a = self.acquisition
        rate = f"{a.sample_rate_hz:g} Hz" if a.sample_rate_hz else "simulation step"
        return (f"MeasurementChain({', '.join(s.name for s in self.sensors)} at {rate}, bits={a.bits}, "
                f"processing={self.processing!r})")
