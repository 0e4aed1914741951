"""A simulated impact (hammer) test: repeated half-sine hits, recorded through a measurement chain.

Each hit is a half-sine force pulse
``F(t) = F0 sin(pi t / tau)`` on ``0 <= t <= tau`` (a modal hammer's contact,
flat spectrum up to about ``1.5/tau`` Hz), applied to the system at rest; the
response is simulated exactly (:func:`febeam.transient.simulate`, modal
superposition) and recorded as the instruments would record it:
:func:`febeam.measurement.measure` with a
:class:`~febeam.measurement.MeasurementChain` (sensor noise as an rms or an
ASD, band limits, anti-alias resampling, pre-trigger, ADC range and bits),
one independent noise realisation per hit from one seeded generator.

``snr_db`` / ``force_snr_db`` are a shorthand for a chain: white noise whose
rms is the stated fraction of the noise-free record's rms, recorded at the
simulation step without ADC.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from .. import _checks
from ..errors import AnalysisError
from ..excitation.signals import Sampled
from ..measurement import Acquisition, MeasuredRecord, MeasurementChain, Sensor, WhiteNoise, measure
from ..measurement.antialias import design_resampler
from ..measurement.noise import NO_NOISE
from ..measurement.sensors import MOTION_QUANTITIES
from ..model.system import LinearSystem
from ..transient import PointForce, simulate, time_grid
from ..transient.outputs import as_output

_PULSE_SAMPLES = 41  # samples of the half-sine (first-order hold between them)


@dataclass(frozen=True, eq=False)
class HammerTest:
    """Records of a simulated hammer test.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Sample times of the record [s]; 0 is the onset of the hit (negative: pre-trigger).
    forces : ndarray, shape (n_hits, n)
        Recorded force of each hit [N] (as the chain's force sensor recorded it).
    responses : ndarray, shape (n_hits, n)
        Recorded response of each hit (SI unit of the response sensor's quantity: m, m/s or m/s^2).
    clean_response : ndarray, shape (n,)
        The response to one hit through the same chain without noise and ADC.
    pulse : float
        Pulse duration tau [s].
    snr_db : float or None
        Response signal-to-noise ratio the chain was built from (rms signal / rms noise, in dB); None when
        the noise was given by a chain, or there is none.
    force_snr_db : float or None
        The same for the force channel.
    chain : MeasurementChain
        The instruments that recorded the hits.
    records : tuple of MeasuredRecord
        One record per hit: every channel with what the chain did to it
        (:meth:`MeasuredRecord.report`, :meth:`MeasuredRecord.to_record`).
    """

    t: np.ndarray
    forces: np.ndarray
    responses: np.ndarray
    clean_response: np.ndarray
    pulse: float
    snr_db: float | None
    force_snr_db: float | None
    chain: MeasurementChain | None = None
    records: tuple[MeasuredRecord, ...] = ()

    @property
    def quantity(self) -> str:
        """What the response channel records: ``"displacement"``, ``"velocity"`` or ``"acceleration"``."""
        return "displacement" if self.chain is None else _response_sensor(self.chain).quantity

    def __repr__(self) -> str:
        noise = f"SNR {self.snr_db} dB" if self.chain is None or self.snr_db is not None else repr(self.chain)
        return (f"HammerTest({self.forces.shape[0]} hits, {self.t.size} samples, dt={self.t[1] - self.t[0]:g} s, "
                f"pulse {self.pulse:g} s, {noise})")


def _response_sensor(chain: MeasurementChain) -> Sensor:
    motion = [s for s in chain.sensors if s.quantity in MOTION_QUANTITIES]
    if len(motion) != 1:
        raise AnalysisError(f"a hammer test records one response: the chain must have one motion sensor, it has "
                            f"{len(motion)} ({', '.join(s.name for s in chain.sensors)})")
    return motion[0]


def _force_sensor(chain: MeasurementChain) -> Sensor | None:
    forces = [s for s in chain.sensors if s.quantity == "force"]
    if len(forces) > 1:
        raise AnalysisError(f"a hammer test records one force: the chain has {len(forces)} force sensors")
    return forces[0] if forces else None


def _rms_noise(x: np.ndarray, snr_db: float | None, name: str) -> WhiteNoise:
    """White noise of rms ``rms(x) 10^(-snr_db/20)`` (none for ``snr_db=None``)."""
    if snr_db is None:
        return NO_NOISE
    snr_db = _checks.finite(name, snr_db, AnalysisError)
    return WhiteNoise(rms=float(np.sqrt(np.mean(x**2))) * 10 ** (-snr_db / 20))


def hammer_test(system: LinearSystem, at, output=None, *, duration: float | None = None, dt: float,
                pulse: float = 1e-3, amplitude: float = 50.0, n_hits: int = 1,
                chain: MeasurementChain | None = None, snr_db: float | None = None,
                force_snr_db: float | None = None, seed=0) -> HammerTest:
    """Simulate repeated hammer hits and what the instruments record of them.

    Parameters
    ----------
    system : LinearSystem
        The structure.
    at : float or str
        Impact point: position along a beam [m], ``"tip"`` or a DOF label.
    output : Output or location, optional
        Where the response is read (as in :func:`febeam.transient.simulate`; default ``"tip"``, displacement),
        for the ``snr_db`` shorthand.  With ``chain`` the chain's response sensor says where and what
        (leave ``output`` out).
    duration : float
        Record length of each hit after its onset [s]: ``round(duration * fs)`` samples (without a chain
        or at the simulation step: ``duration / dt`` samples, the last at ``duration - dt``); long enough
        for the response to decay.  Default: the chain's ``record_length``; when both are given they
        must agree.  The simulation runs past the record by the anti-alias filter's half-length, so no
        recorded sample feels the end of the simulation.
    dt : float
        Simulation step [s] (the sampling interval when the chain records at the simulation step).
    pulse : float
        Half-sine contact time tau [s], at least 2 dt.
    amplitude : float
        Peak force F0 [N].
    n_hits : int
        Repeated hits (identical excitation, independent noise).
    chain : MeasurementChain, optional
        The instruments (e.g. a model file's ``[measurement]``): one response sensor (a vibrometer or an
        accelerometer, its quantity simulated directly) and optionally a force sensor (without one the
        force is recorded as simulated).  Its acquisition sets the sampling rate, pre-trigger and ADC.
    snr_db, force_snr_db : float, optional
        Without ``chain``: response and force signal-to-noise ratios [dB], rms over the noise-free record,
        i.e. white noise of rms ``rms(x) 10^(-snr_db/20)`` recorded at the simulation step without ADC;
        None: noise-free.  Not with ``chain`` (give the sensors' noise there).
    seed : int, numpy.random.Generator or None
        Source of the noise: all hits draw from ``numpy.random.default_rng(seed)`` in turn, each hit's
        channels in the chain's sensor order.

    Returns
    -------
    HammerTest

    Raises
    ------
    AnalysisError
        For a non-positive duration, step, pulse or amplitude, a pulse shorter than 2 dt, both ``chain``
        and an SNR or ``output``, a chain without exactly one response sensor, or a duration that
        disagrees with the chain's record length.
    """
    dt = _checks.positive("dt", dt, AnalysisError)
    pulse = _checks.positive("pulse", pulse, AnalysisError)
    amplitude = _checks.positive("amplitude", amplitude, AnalysisError)
    n_hits = _checks.count("n_hits", n_hits, 1, AnalysisError)
    if pulse < 2 * dt:
        raise AnalysisError(f"pulse must be at least 2 dt = {2 * dt:g} s to be sampled, got {pulse:g} s")
    if chain is not None:
        if not isinstance(chain, MeasurementChain):
            raise AnalysisError(f"chain must be a MeasurementChain, got {type(chain).__name__}")
        for name, v in (("snr_db", snr_db), ("force_snr_db", force_snr_db), ("output", output)):
            if v is not None:
                raise AnalysisError(f"{name} = {v!r} cannot be combined with chain: the chain's sensors give the "
                                    "noise and the response point; give one or the other")
        sensor = _response_sensor(chain)
        _force_sensor(chain)
        out = sensor.output()
        duration = _record_length(duration, chain.acquisition.record_length)
    else:
        out = as_output("tip" if output is None else output)
        if duration is None:
            raise AnalysisError("duration (the record length [s]) is needed without a chain")
        duration = _checks.positive("duration", duration, AnalysisError)
    acq = chain.acquisition if chain is not None else Acquisition()
    # the simulated history: the record, and the anti-alias filter's reach beyond it when resampled
    if acq.sample_rate_hz is None:
        t_sim = time_grid(duration, dt)[:-1]  # n = duration / dt samples: record length n dt, FFT step 2 pi / duration
    else:
        fs = float(acq.sample_rate_hz)
        reach = design_resampler(fs, dt, acq.passband, acq.attenuation_db).half_length
        t_sim = time_grid(duration - 1.0 / fs + reach + 2 * dt, dt)
    tp = np.linspace(0.0, pulse, _PULSE_SAMPLES)
    force = Sampled(tp, amplitude * np.sin(math.pi * tp / pulse), name=f"half-sine {pulse:g} s")
    res = simulate(system, PointForce(force, at=at), t_sim, outputs=(out,), progress="")
    x = np.asarray(res.outputs[res.names[0]], dtype=float)
    f = np.asarray(res.load, dtype=float)
    if chain is None:  # the SNR shorthand: white noise of a stated fraction of the record's rms
        chain = MeasurementChain((Sensor("force", "drive", _rms_noise(f, force_snr_db, "force_snr_db")),
                                  Sensor(out.quantity, getattr(out.at, "name", out.at), _rms_noise(x, snr_db, "snr_db"),
                                         name="response")))
    else:
        chain = MeasurementChain(chain.sensors, dataclasses.replace(acq, record_length=duration), chain.processing)
    recording = chain.with_force()
    sensor, fsensor = _response_sensor(recording), _force_sensor(recording)
    signals = {sensor.quantity: x, "force": f}
    rng = np.random.default_rng(seed)
    records = tuple(measure(t_sim, signals, recording, rng) for _ in range(n_hits))
    clean = measure(t_sim, signals, recording.noise_free(), 0)
    forces = np.array([r[fsensor.name] for r in records])
    responses = np.array([r[sensor.name] for r in records])
    clean_response = np.array(clean[sensor.name])
    for a in (forces, responses, clean_response):
        a.setflags(write=False)
    return HammerTest(records[0].t, forces, responses, clean_response, pulse,
                      None if snr_db is None else float(snr_db),
                      None if force_snr_db is None else float(force_snr_db), chain, records)


def _record_length(duration, record_length) -> float:
    if duration is None:
        if record_length is None:
            raise AnalysisError("duration (the record length [s]) is needed: the chain's acquisition states no "
                                "record_length")
        return float(record_length)
    duration = _checks.positive("duration", duration, AnalysisError)
    if record_length is not None and not math.isclose(duration, record_length, rel_tol=1e-9):
        raise AnalysisError(f"duration = {duration!r} s disagrees with the chain's record_length = {record_length!r} s; "
                            "give one of them")
    return duration
