"""allantools' seven deviation functions, computed by gyronoise's engine.

``import gyronoise.allantools as allantools`` lets code written for allantools
(github.com/aewallin/allantools, version 2024.06) run unchanged: :func:`adev`,
:func:`oadev`, :func:`mdev`, :func:`tdev`, :func:`hdev`, :func:`ohdev` and :func:`totdev`
take allantools' arguments ``(data, rate=1.0, data_type="phase", taus=None)`` and return
its tuple ``(taus, devs, errors, ns)`` of float64 arrays, with its conventions:

* data_type "phase": phase (time error) in s; "freq": fractional frequency
  (dimensionless), NaN at either end dropped, the mean removed and integrated to phase
  x_0 = 0, x_k = x_{k-1} + y_k / rate (N frequency points give N + 1 phase points).
* taus: None or [] -> "octave" (m = 2^k up to 2^floor(log2 N)); "decade" (1, 2, 4 x 10^k
  up to 10^floor(log10 N)); "all" (every m); "log10" (10 log10 N points from 1 to N);
  a list or array of taus in s, each rounded to the nearest multiple m of 1 / rate (half
  to even). Only 0 < m < N is kept, sorted, duplicates dropped, N the phase points.
* a tau is returned only where the estimator averages at least two terms (ns >= 2),
  with ns allantools' term count; nothing left raises UserWarning, as allantools does.
* errors = devs / sqrt(ns): allantools' simple error column, not a confidence interval
  (gyronoise.allan gives the chi-square interval with the Greenhall-Riley EDF).

The deviations come from gyronoise.allan on the explicit tau list (noise type fixed:
these functions return no interval, so none is identified). TOTDEV beyond the engine's
last factor (N - 1) / 2 is the engine's overlapping ADEV of the reflected record's
slice that holds exactly those N - 2 terms. Where allantools and this layer differ
(bad input: NaN, constant data, records shorter than the engine accepts), and where
allantools and Stable32 disagree: docs/allantools-compat.md.
"""
from __future__ import annotations

import os
from typing import Any, Union

import numpy as np

from . import InputError
from . import allan as _allan

__all__ = ["adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev"]

Taus = Union[None, str, list, tuple, np.ndarray]
Result = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]

# The engine's EDF needs a noise type; with none identified it takes white FM. The
# value changes nothing returned here (devs, errors and ns do not depend on it).
_FIXED_ALPHA = 0

# Worker threads of the engine's sums: the CPUs this process may run on, at most 8. The
# engine's results are bit-identical for any thread count (fixed-order chunked sums).
_THREADS = max(1, min(8, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                      else (os.cpu_count() or 1)))


def _input_error(rule: str, key: str, value: Any) -> Exception:
    """gyronoise.InputError (a ValueError) with the attributes the engine's errors carry;
    the value cut to 80 characters (with its length) as the engine shows values."""
    shown = str(value)
    if len(shown) > 80:
        shown = f"{shown[:77]}... ({len(shown)} characters)"
    error = InputError(f"key '{key}': value '{shown}': {rule}")
    error.key, error.value, error.source, error.line, error.rule = key, shown, "", 0, rule
    return error


def _checked_rate(rate: Any) -> float:
    value = float(rate)
    if not np.isfinite(value) or value <= 0.0:
        raise _input_error("the sample rate must be a finite number > 0 Hz", "rate", rate)
    return value


def _samples(data: Any, data_type: str) -> np.ndarray:
    """The samples as a 1-D float64 array, read in place when they already are one.

    Frequency data lose NaN at either end (allantools trims them before integrating);
    a NaN inside either kind is refused by the engine."""
    if data_type not in ("phase", "freq"):
        raise _input_error('data_type must be "phase" or "freq"', "data_type", data_type)
    try:
        values = np.asarray(data, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise _input_error(f"data must be real numbers ({error})", "data",
                           type(data).__name__) from None
    if values.ndim != 1:
        raise _input_error("data must be one-dimensional", "data", f"shape {values.shape}")
    if data_type == "freq" and values.size and (np.isnan(values[0]) or np.isnan(values[-1])):
        numbers = np.flatnonzero(~np.isnan(values))
        values = values[numbers[0]:numbers[-1] + 1] if numbers.size else values[:0]
    if values.size == 0:
        raise _input_error("data hold no samples", "data", "[]")
    return values


def _candidate_taus(taus: Taus, n_phase: int, rate: float) -> np.ndarray:
    """allantools' tau list for N phase points, before rounding (s)."""
    tau0 = 1.0 / rate
    if taus is None or (isinstance(taus, list) and len(taus) == 0):
        taus = "octave"
    if isinstance(taus, str):
        if taus == "octave":
            top = int(np.floor(np.log2(n_phase)))
            return tau0 * np.logspace(0, top, top + 1, base=2.0)
        if taus == "decade":
            top = int(np.floor(np.log10(n_phase)))
            return tau0 * np.array([f * 10.0 ** k for k in range(top + 1) for f in (1.0, 2.0, 4.0)])
        if taus == "all":
            return tau0 * np.linspace(1.0, n_phase, n_phase)
        if taus == "log10":
            top = np.log10(n_phase)
            return tau0 * np.logspace(0, top, int(10 * top), base=10.0)
        raise _input_error('taus must be None, "all", "octave", "decade", "log10" or a list of '
                           "taus in s", "taus", taus)
    listed = np.asarray(taus, dtype=np.float64).ravel()
    if not np.all(np.isfinite(listed)):
        raise _input_error("every tau must be a finite number of seconds", "taus", taus)
    return listed


def _averaging_factors(taus: Taus, n_phase: int, rate: float) -> np.ndarray:
    """The factors m = round(tau * rate) with 0 < m < N, sorted and unique (as float64)."""
    m = np.round(_candidate_taus(taus, n_phase, rate) * rate)
    return np.unique(m[(m > 0) & (m < n_phase)])


def _term_counts(function: str, n_phase: int, m: np.ndarray) -> np.ndarray:
    """allantools' term count of each factor: what it calls n (ns) and divides by.

    Decimated estimators (adev, hdev) use every m-th phase point: ceil(N/m) points,
    hence ceil(N/m) - 2 second and ceil(N/m) - 3 third differences; the overlapping ones
    N - 2m and N - 3m; mdev (and tdev) N - 3m + 1 inner sums; totdev the N - 2 centres
    of the reflected record at every m."""
    points = np.ceil(n_phase / m)
    counts = {"adev": points - 2, "hdev": points - 3, "oadev": n_phase - 2 * m,
              "ohdev": n_phase - 3 * m, "mdev": n_phase - 3 * m + 1, "tdev": n_phase - 3 * m + 1,
              "totdev": np.full_like(m, n_phase - 2.0)}[function]
    return np.maximum(counts, 0.0)


def _engine(values: np.ndarray, rate: float, data_type: str, function: str,
            m: np.ndarray) -> np.ndarray:
    """The deviations of gyronoise.allan at factors m (dimensionless, phase in s)."""
    kind, unit = ("angle", "s") if data_type == "phase" else ("rate", "1")
    curve = _allan(values, rate=rate, input_kind=kind, estimators=(function,),
                   taus=list(m / rate), noise_id=_FIXED_ALPHA, units=unit,
                   threads=_THREADS)[function]
    return np.asarray(curve.deviation, dtype=np.float64)


def _phase_seconds(values: np.ndarray, rate: float, data_type: str) -> np.ndarray:
    """The phase of the samples in s, integrated as the engine does for freq data."""
    if data_type == "phase":
        return values
    phase = np.empty(values.size + 1)
    phase[0] = 0.0
    np.cumsum((values - values.mean()) / rate, out=phase[1:])
    return phase


def _reflected_totdev(values: np.ndarray, rate: float, data_type: str,
                      m: np.ndarray) -> np.ndarray:
    """TOTDEV at factors past the engine's last, (N - 1) / 2.

    TOTVAR(m) averages the N - 2 second differences at lag m centred on the inner phase
    points x_1 .. x_{N-2} of the record reflected at both ends, x*_{-j} = 2 x_0 - x_j and
    x*_{N-1+j} = 2 x_{N-1} - x_{N-1-j} (NIST SP 1065 eq. 25; docs/allantools-compat.md
    "TOTDEV"). Those are exactly the terms of the overlapping AVAR of the slice
    x*_{1-m} .. x*_{N-2+m}, whose N - 2 + 2m points hold N - 2 lag-m differences: the
    engine's OADEV of that slice is TOTDEV, for any m <= N - 1."""
    x = _phase_seconds(values, rate, data_type)
    n = x.size
    inner_reversed = x[n - 2:0:-1]
    reflected = np.concatenate((2.0 * x[0] - inner_reversed, x, 2.0 * x[-1] - inner_reversed))
    origin = n - 2  # index of x_0 in `reflected`
    devs = np.empty(m.size)
    for k, factor in enumerate(m.astype(np.int64)):
        piece = reflected[origin + 1 - factor: origin + n - 1 + factor]
        devs[k] = _engine(np.ascontiguousarray(piece), rate, "phase", "oadev",
                          np.array([float(factor)]))[0]
    return devs


def _deviations(values: np.ndarray, rate: float, data_type: str, function: str,
                m: np.ndarray, n_phase: int) -> np.ndarray:
    if function != "totdev":
        return _engine(values, rate, data_type, function, m)
    in_engine = 2 * m <= n_phase - 1  # the engine's TOTDEV stops at (N - 1) / 2
    devs = np.empty(m.size)
    if np.any(in_engine):
        devs[in_engine] = _engine(values, rate, data_type, function, m[in_engine])
    if not np.all(in_engine):
        devs[~in_engine] = _reflected_totdev(values, rate, data_type, m[~in_engine])
    return devs


def _compute(function: str, data: Any, rate: float, data_type: str, taus: Taus) -> Result:
    rate = _checked_rate(rate)
    values = _samples(data, data_type)
    n_phase = values.size + (1 if data_type == "freq" else 0)
    m = _averaging_factors(taus, n_phase, rate)
    ns = _term_counts(function, n_phase, m)
    keep = ns > 1
    m, ns = m[keep], ns[keep]
    if m.size == 0:
        raise UserWarning(f"{function}: no tau of {taus!r} leaves two terms on {n_phase} phase "
                          "points (allantools raises UserWarning here too)")
    devs = _deviations(values, rate, data_type, function, m, n_phase)
    return m / rate, devs, devs / np.sqrt(ns), ns


def adev(data: Any, rate: float = 1.0, data_type: str = "phase", taus: Taus = None) -> Result:
    """Allan deviation (non-overlapping), allantools' ``adev``.

    data: phase in s (data_type "phase") or fractional frequency (data_type "freq").
    rate: sample rate, Hz. taus: None/"octave", "decade", "all", "log10" or taus in s.
    Returns (taus s, devs dimensionless, errors = devs / sqrt(ns), ns terms averaged).
    NIST SP 1065 eq. 6-7."""
    return _compute("adev", data, rate, data_type, taus)


def oadev(data: Any, rate: float = 1.0, data_type: str = "phase", taus: Taus = None) -> Result:
    """Overlapping Allan deviation, allantools' ``oadev``.

    data: phase in s (data_type "phase") or fractional frequency (data_type "freq").
    rate: sample rate, Hz. taus: None/"octave", "decade", "all", "log10" or taus in s.
    Returns (taus s, devs dimensionless, errors = devs / sqrt(ns), ns terms averaged).
    NIST SP 1065 eq. 11."""
    return _compute("oadev", data, rate, data_type, taus)


def mdev(data: Any, rate: float = 1.0, data_type: str = "phase", taus: Taus = None) -> Result:
    """Modified Allan deviation, allantools' ``mdev``.

    data: phase in s (data_type "phase") or fractional frequency (data_type "freq").
    rate: sample rate, Hz. taus: None/"octave", "decade", "all", "log10" or taus in s.
    Returns (taus s, devs dimensionless, errors = devs / sqrt(ns), ns terms averaged).
    NIST SP 1065 eq. 14."""
    return _compute("mdev", data, rate, data_type, taus)


def tdev(data: Any, rate: float = 1.0, data_type: str = "phase", taus: Taus = None) -> Result:
    """Time deviation tau MDEV / sqrt(3), allantools' ``tdev``.

    data: phase in s (data_type "phase") or fractional frequency (data_type "freq").
    rate: sample rate, Hz. taus: None/"octave", "decade", "all", "log10" or taus in s.
    Returns (taus s, devs s, errors = devs / sqrt(ns) s, ns terms averaged).
    NIST SP 1065 eq. 15."""
    return _compute("tdev", data, rate, data_type, taus)


def hdev(data: Any, rate: float = 1.0, data_type: str = "phase", taus: Taus = None) -> Result:
    """Hadamard deviation (non-overlapping), allantools' ``hdev``.

    data: phase in s (data_type "phase") or fractional frequency (data_type "freq").
    rate: sample rate, Hz. taus: None/"octave", "decade", "all", "log10" or taus in s.
    Returns (taus s, devs dimensionless, errors = devs / sqrt(ns), ns terms averaged).
    NIST SP 1065 eq. 17-18."""
    return _compute("hdev", data, rate, data_type, taus)


def ohdev(data: Any, rate: float = 1.0, data_type: str = "phase", taus: Taus = None) -> Result:
    """Overlapping Hadamard deviation, allantools' ``ohdev``.

    data: phase in s (data_type "phase") or fractional frequency (data_type "freq").
    rate: sample rate, Hz. taus: None/"octave", "decade", "all", "log10" or taus in s.
    Returns (taus s, devs dimensionless, errors = devs / sqrt(ns), ns terms averaged).
    NIST SP 1065 eq. 20."""
    return _compute("ohdev", data, rate, data_type, taus)


def totdev(data: Any, rate: float = 1.0, data_type: str = "phase", taus: Taus = None) -> Result:
    """Total deviation, allantools' ``totdev`` (no bias correction, as allantools).

    data: phase in s (data_type "phase") or fractional frequency (data_type "freq").
    rate: sample rate, Hz. taus: None/"octave", "decade", "all", "log10" or taus in s.
    Returns (taus s, devs dimensionless, errors = devs / sqrt(ns), ns terms averaged).
    ns = N - 2 at every tau, for every m < N. NIST SP 1065 eq. 25."""
    return _compute("totdev", data, rate, data_type, taus)
