"""A root and a minimum of a scalar function of one variable on a bracket.

* :func:`bracketed_root` — a sign change of a continuous f on [a, b]:
  Brent's method, inverse quadratic and secant interpolation (superlinear)
  with a bisection step whenever interpolation would not shrink the bracket
  fast enough, so that it never takes more than about three times the steps
  of plain bisection;
* :func:`bracketed_minimum` — the minimum of a unimodal f on [a, b]:
  Brent's golden-section search with parabolic interpolation (superlinear
  on a smooth minimum, never worse than the golden section's 0.618 per
  evaluation).

Both keep a bracket that provably contains the answer and stop on an
absolute-plus-relative width, so the tolerance of the result is known in
advance.  Written on the standard library alone: the closed-form Q_eff of a
sweep (:mod:`febeam.frequency.theory`) needs a few such roots, and they are
not worth the import of :mod:`scipy.optimize` (~0.1 s of CPU after the rest of a run).
"""

from __future__ import annotations

import math
import sys
from typing import Callable

from .. import _checks
from ..errors import AnalysisError, ConvergenceError

EPS = sys.float_info.epsilon  # 2.2e-16, double precision
_GOLDEN_STEP = (3.0 - math.sqrt(5.0)) / 2.0  # 0.382: a golden-section point divides its bracket 0.382 : 0.618


def _value(f: Callable[[float], float], x: float, what: str) -> float:
    v = float(f(x))
    if not math.isfinite(v):
        raise AnalysisError(f"{what}: f({x!r}) = {v!r}; the function must be finite on the bracket")
    return v


def _bracket(a, b, what: str) -> tuple[float, float]:
    lo, hi = float(a), float(b)
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        raise AnalysisError(f"{what} needs a bracket a < b of finite numbers, got a={a!r}, b={b!r}")
    return lo, hi


def _tolerances(xtol, rtol, what: str) -> tuple[float, float]:
    xtol, rtol = float(xtol), float(rtol)
    if not (math.isfinite(xtol) and xtol >= 0):
        raise AnalysisError(f"{what}: xtol must be finite and >= 0, got {xtol!r}")
    if not (math.isfinite(rtol) and rtol >= 4 * EPS):
        raise AnalysisError(f"{what}: rtol must be finite and >= 4 eps = {4 * EPS:.3g} (the spacing of doubles), "
                            f"got {rtol!r}")
    return xtol, rtol


def bracketed_root(f: Callable[[float], float], a: float, b: float, *, xtol: float = 1e-14,
                   rtol: float = 4 * EPS, maxiter: int = 200) -> float:
    """A root of ``f`` between ``a`` and ``b``, where f changes sign.

    Parameters
    ----------
    f : callable
        ``f(x) -> float``, continuous and finite on [a, b] (units of f arbitrary).
    a, b : float
        Bracket, ``a < b``, with ``f(a)`` and ``f(b)`` of opposite signs (or
        one of them 0) (units of x).
    xtol, rtol : float
        Absolute (units of x, >= 0) and relative (>= 4 eps) tolerance,
        ``tol = xtol + rtol |x|``: the search stops when the bracket is at
        most ``2 tol`` wide.
    maxiter : int
        Evaluations of f allowed after the two at the ends.

    Returns
    -------
    float
        The end of the final bracket with the smaller ``|f|``: within
        ``2 (xtol + rtol |x|)`` of a sign change of f (a root, for a
        continuous f); x itself if ``f(x) == 0`` was met on the way.

    Raises
    ------
    AnalysisError
        The bracket is not ordered and finite, f is not finite at a point
        tried, or f(a) and f(b) have the same sign.
    ConvergenceError
        ``maxiter`` evaluations did not reach the tolerance (it takes at most
        about three times the ~log2((b - a) / tol) steps of bisection).

    Notes
    -----
    Brent's method (R. P. Brent, *Algorithms for Minimization without
    Derivatives*, 1973, ch. 4).  The bracket [x, y] always holds a sign
    change, x being the end with the smaller ``|f|``.  Each step tries the
    interpolation through the last iterates: inverse quadratic through three
    distinct ones, :math:`x = \\sum_j x_j \\prod_{k \\ne j} f_k / (f_k - f_j)`,
    else the secant through two.  The step is kept when it lands within the
    three quarters of the bracket next to x and is less than half the step
    before the last; otherwise the step is a bisection, so that the bracket
    halves at least every third step.  A step shorter than tol is lengthened
    to tol, which ends the search with a bracket of width tol about the root.
    """
    what = "bracketed_root"
    lo, hi = _bracket(a, b, what)
    xtol, rtol = _tolerances(xtol, rtol, what)
    maxiter = _checks.count("maxiter", maxiter, 1, AnalysisError)
    flo, fhi = _value(f, lo, what), _value(f, hi, what)
    if flo == 0.0:
        return lo
    if fhi == 0.0:
        return hi
    if (flo > 0) == (fhi > 0):
        raise AnalysisError(f"{what}: f has the same sign at both ends of [{lo!r}, {hi!r}] "
                            f"(f(a) = {flo:.6g}, f(b) = {fhi:.6g}); no sign change is bracketed")
    x, fx = hi, fhi  # the latest iterate; after the swap below, the best end of the bracket
    y, fy = lo, flo  # the other end: f(y) and f(x) have opposite signs
    w, fw = lo, flo  # the iterate before x (the third interpolation point)
    step = last = hi - lo  # the latest step and the one before it
    for _ in range(maxiter):
        if abs(fy) < abs(fx):  # keep the smaller |f| in x
            w, fw = x, fx
            x, fx, y, fy = y, fy, x, fx
        tol = xtol + rtol * abs(x)
        half = 0.5 * (y - x)  # from x to the middle of the bracket
        if abs(half) <= tol:
            return x
        bisect = True
        if abs(last) >= tol and abs(fw) > abs(fx):
            ratio = fx / fw
            if w == y:  # two distinct points: the secant through x and y
                num, den = 2.0 * half * ratio, 1.0 - ratio
            else:  # three: inverse quadratic interpolation through w, x, y
                q, r = fw / fy, fx / fy
                num = ratio * (2.0 * half * q * (q - r) - (x - w) * (r - 1.0))
                den = (q - 1.0) * (r - 1.0) * (ratio - 1.0)
            if num > 0:
                den = -den
            else:
                num = -num
            # the step num / den: towards y, inside 3/4 of the bracket, and less than half the step before last
            if 2.0 * num < min(3.0 * half * den - abs(tol * den), abs(last * den)):
                last, step = step, num / den
                bisect = False
        if bisect:
            step = last = half
        w, fw = x, fx
        x = x + (step if abs(step) > tol else math.copysign(tol, half))
        fx = _value(f, x, what)
        if fx == 0.0:
            return x
        if (fx > 0) == (fy > 0):  # the sign change now lies between x and the previous iterate
            y, fy = w, fw
            step = last = x - w
    raise ConvergenceError(f"{what}: no root to within {xtol:g} + {rtol:g} |x| after {maxiter} evaluations; "
                           f"the bracket is [{min(x, y)!r}, {max(x, y)!r}]")


def bracketed_minimum(f: Callable[[float], float], a: float, b: float, *, xtol: float = 1e-8,
                      rtol: float = 1e-10, maxiter: int = 200) -> tuple[float, float]:
    """The minimum of a unimodal ``f`` on [a, b].

    Parameters
    ----------
    f : callable
        ``f(x) -> float``, finite on [a, b] and unimodal there (decreasing,
        then increasing; units arbitrary).
    a, b : float
        Bracket, ``a < b`` (units of x).
    xtol, rtol : float
        Absolute (units of x, >= 0) and relative (>= 4 eps) tolerance on the
        minimiser, ``tol = xtol + rtol |x|``.  Below ``sqrt(eps) |x|`` the
        values of a smooth f near its minimum differ by round-off only, so a
        smaller tol buys nothing.
    maxiter : int
        Evaluations of f allowed after the first.

    Returns
    -------
    x : float
        The point of the smallest value evaluated: within ``2 tol`` of the
        minimiser (or of an end of [a, b], if f is monotonic there).
    fx : float
        ``f(x)``.  Near a smooth minimum its error is of second order,
        :math:`\\sim f''(x)\\,(2\\,\\mathrm{tol})^2 / 2`.

    Raises
    ------
    AnalysisError
        The bracket is not ordered and finite, or f is not finite at a point tried.
    ConvergenceError
        ``maxiter`` evaluations did not reach the tolerance.

    Notes
    -----
    Brent's minimisation (R. P. Brent, *Algorithms for Minimization without
    Derivatives*, 1973, ch. 5): golden-section search, which shrinks the
    bracket by 0.618 per evaluation whatever f is, sped up by the vertex of
    the parabola through the three best points so far,
    :math:`u = x - \\frac{1}{2}\\frac{(x-w)^2 (f_x - f_v) - (x-v)^2 (f_x - f_w)}{(x-w)(f_x - f_v) - (x-v)(f_x - f_w)}`,
    whenever that vertex lies inside the bracket and moves less than half the
    step before last (superlinear convergence on a smooth minimum); no
    point is placed closer than tol to one already evaluated.  It stops when
    both ends of the bracket are within ``2 tol`` of the best point.
    """
    what = "bracketed_minimum"
    lo, hi = _bracket(a, b, what)
    xtol, rtol = _tolerances(xtol, rtol, what)
    maxiter = _checks.count("maxiter", maxiter, 1, AnalysisError)
    x = w = v = lo + _GOLDEN_STEP * (hi - lo)  # best, second-best and previous second-best points
    fx = fw = fv = _value(f, x, what)
    step = last = 0.0  # the latest step and the one before it
    for _ in range(maxiter):
        tol = xtol + rtol * abs(x)
        mid = 0.5 * (lo + hi)
        if max(x - lo, hi - x) <= 2.0 * tol:
            return x, fx
        golden = True
        if abs(last) > tol:  # try the parabola through x, w, v: its vertex is x + num / den
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            num = (x - v) * q - (x - w) * r
            den = 2.0 * (q - r)
            if den > 0:
                num = -num
            else:
                den = -den
            if abs(num) < abs(0.5 * den * last) and den * (lo - x) < num < den * (hi - x):
                last, step = step, num / den
                golden = False
                if (x + step) - lo < 2.0 * tol or hi - (x + step) < 2.0 * tol:  # not next to an end
                    step = math.copysign(tol, mid - x)
        if golden:  # into the larger part of the bracket
            last = (hi - x) if x < mid else (lo - x)
            step = _GOLDEN_STEP * last
        u = x + (step if abs(step) >= tol else math.copysign(tol, step))
        fu = _value(f, u, what)
        if fu <= fx:  # u is the new best: the bracket is cut at x
            if u < x:
                hi = x
            else:
                lo = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:  # the bracket is cut at u
            if u < x:
                lo = u
            else:
                hi = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v == x or v == w:
                v, fv = u, fu
    raise ConvergenceError(f"{what}: the bracket [{lo!r}, {hi!r}] is still wider than 2 ({xtol:g} + {rtol:g} |x|) "
                           f"about the best point {x!r} after {maxiter} evaluations")
