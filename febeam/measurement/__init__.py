"""The measurement chain: what the instruments of a test would record, and how it is processed.

The simulation predicts the ideal, noise-free response; a test records it
through sensors (noise, band limit, range) and an acquisition (anti-alias
filter, sampling rate, record, ADC bits).  :func:`measure` applies that chain
to simulated histories and returns a :class:`MeasuredRecord` that reports
every clipped sample and the quantisation step; :mod:`.processing` holds the
named steps from the record to the target FRF (the paper's preset and the
recommended one), and :func:`usable_record` the length of record worth
transforming.

The names below are loaded on first use (PEP 562 ``__getattr__``), as in
:mod:`febeam`: reading a model file's ``[measurement]`` table needs only the
chain's description (:mod:`.chain`, :mod:`.config`), not the filters, the
resampler and the FRF processing that a measurement runs.
"""

from __future__ import annotations

import sys
import types

from .._lazy import lazy_names

# public name -> the module that defines it (relative to this package)
_LAZY = {
    "Acquisition": ".acquisition",
    **dict.fromkeys(("Digitised", "digitise"), ".adc"),
    **dict.fromkeys(("Resampler", "design_resampler"), ".antialias"),
    "MeasurementChain": ".chain",
    "measurement_from_dict": ".config",
    "measure": ".measure",
    "WhiteNoise": ".noise",
    **dict.fromkeys(("PRESETS", "best_processing", "paper_processing"), ".presets"),
    **dict.fromkeys(("BandPass", "GateForce", "IntegrateVelocity", "Processed", "Processing", "SelectBand",
                     "TargetTransform", "Truncate", "transfer_function"), ".processing"),
    **dict.fromkeys(("Channel", "MeasuredRecord"), ".record"),
    **dict.fromkeys(("Sensor", "force_sensor", "vibrometer"), ".sensors"),
    "usable_record": ".usable",
}

#: Modules of this package reachable as attributes (``febeam.measurement.processing``) without an explicit import.
_SUBMODULES = ("acquisition", "adc", "antialias", "chain", "config", "noise", "presets", "processing", "record",
               "sensors", "usable")

__all__ = sorted(_LAZY)


__getattr__, __dir__ = lazy_names(globals(), _LAZY, _SUBMODULES)


class _Package(types.ModuleType):
    """This package's module type: the function :func:`measure` keeps its name when its module is imported.

    The import system binds every imported submodule as an attribute of its package, so importing
    ``febeam.measurement.measure`` (the module) before the name ``measure`` was first looked up would
    hide the function behind the module of the same name.
    """

    def __setattr__(self, name: str, value) -> None:
        if name == "measure" and isinstance(value, types.ModuleType):
            value = value.measure
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
