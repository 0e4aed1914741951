"""The two standard processings: the paper's, and the recommended default."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .processing import Processing

#: The preset names, which a model file's ``[measurement] processing`` and :class:`MeasurementChain` accept;
#: checking a name does not import the processing steps.
PRESETS = ("paper", "best")


def paper_processing(drift: str = "linear") -> Processing:
    """The paper's processing (section 4): velocity integrated to x, T⁻¹, DFT at Δf = 1/T.

    Parameters
    ----------
    drift : str
        Drift handling of the integration (:class:`IntegrateVelocity`); the
        paper does not say, a linear detrend is assumed.
    """
    from .processing import IntegrateVelocity, Processing, TargetTransform

    return Processing((IntegrateVelocity(drift), TargetTransform()), "paper")


def best_processing(gate: float | None = None, stop: float | None = None,
                    band: tuple[float, float] | None = None, points: int = 401) -> Processing:
    """The default processing: velocity (no integration), force gated, usable record, band.

    Parameters
    ----------
    gate : float, optional
        End of the burst [s]: the force is zeroed after it (:class:`GateForce`).
    stop : float, optional
        End of the usable record [s] (:func:`febeam.measurement.usable_record`).
    band : (float, float), optional
        DFT band around the target mode [rad/s] (:class:`SelectBand`).
    points : int
        Frequencies in the band.

    Notes
    -----
    A step whose parameter is None is left out (and absent from the steps list).
    """
    from .processing import GateForce, Processing, SelectBand, TargetTransform, Truncate

    steps = []
    if gate is not None:
        steps.append(GateForce(gate))
    steps.append(TargetTransform())
    if stop is not None:
        steps.append(Truncate(stop))
    if band is not None:
        steps.append(SelectBand(band[0], band[1], points))
    return Processing(tuple(steps), "best")
