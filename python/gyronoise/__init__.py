"""gyronoise from Python: the engine of the ``gyronoise`` CLI on NumPy arrays.

Functions (SI inside: rad, s; each docstring states its units):

* :func:`allan` -- Allan-family deviations with confidence intervals (``gyronoise allan``).

Errors: every rule an input breaks raises :class:`InputError` (a ``ValueError``) with
``key`` (the argument) and ``value``; no result holds a NaN.
Build and install: README.md, "Python module".
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Optional, Union

import numpy as np

from . import _gyronoise
from ._gyronoise import InputError

__version__ = _gyronoise.__version__

__all__ = ["AllanResult", "InputError", "allan", "__version__"]

Taus = Union[str, Sequence[float], np.ndarray]


class AllanResult:
    """One estimator's curve, as ``gyronoise allan`` reports it.

    Attributes (NumPy arrays, one entry per tau, ascending):
      tau_s      averaging time, s
      m          averaging factor (tau = m * tau0), int64
      n          terms averaged (Stable32's "#"), int64
      deviation  the estimate, in ``unit``
      ci_low, ci_high  confidence interval at the requested level, in ``unit``
      edf        equivalent degrees of freedom of each point
      alpha      power-law noise type behind each EDF (S_y(f) ~ f^alpha), int64
    and ``estimator`` (e.g. "oadev"), ``unit`` (the deviations' unit symbol: the record's
    rate unit or ``output_units``; TDEV the angle unit it integrates to), ``tau0_s``
    (sample interval, s) and ``n_phase_points`` (phase points the estimates came from).
    """

    __slots__ = ("estimator", "unit", "tau0_s", "n_phase_points", "tau_s", "m", "n", "deviation",
                 "ci_low", "ci_high", "edf", "alpha")

    def __init__(self, fields: dict[str, Any]) -> None:
        for name in self.__slots__:
            setattr(self, name, fields[name])

    def __len__(self) -> int:
        return len(self.tau_s)

    def __repr__(self) -> str:
        return (f"AllanResult(estimator={self.estimator!r}, unit={self.unit!r}, points={len(self)}, "
                f"tau_s=[{self.tau_s[0]:g} .. {self.tau_s[-1]:g}])" if len(self) else
                f"AllanResult(estimator={self.estimator!r}, points=0)")


def allan(data: Any, rate: float = 1.0, input_kind: str = "rate",
          estimators: Union[str, Sequence[str]] = ("oadev",), taus: Taus = "octave",
          confidence: float = 0.683, noise_id: Union[str, int] = "auto", edf_model: str = "sampled",
          units: Optional[str] = None, output_units: Optional[str] = None,
          threads: int = 1) -> dict[str, AllanResult]:
    """Allan-family deviations of a record, with confidence intervals (``gyronoise allan``).

    data: 1-D array-like of samples. A float64 C-contiguous ndarray is read in place (no
        copy); other real dtypes and sequences are converted once. Slice it to analyse a
        stretch (the CLI's --start/--end).
    rate: sample rate, Hz, in (0, 1e9]; tau0 = 1 / rate s.
    input_kind: "rate" (rate or fractional-frequency samples, averages over each interval)
        or "angle" (integrated angle or phase samples).
    estimators: "adev", "oadev", "mdev", "tdev", "hdev", "ohdev", "totdev": one name, a
        comma-separated string or a sequence, no duplicates.
    taus: "octave" (m = 1, 2, 4, ...), "decade" (1, 2, 4, 10, 20, ...), "all" (Stable32's
        thinned all-tau), "log:K" (K per decade), or a sequence of taus in s (multiples of
        tau0; a tau past the largest factor the estimator is defined at is refused).
    confidence: two-sided probability of [ci_low, ci_high] (chi-square with the
        Greenhall-Riley EDF); 0.683 is Stable32's default.
    noise_id: "auto", "stable32" or a fixed integer alpha in -4..2 (2 white PM, 1 flicker
        PM, 0 white FM / ARW, -1 flicker FM / bias instability, -2 RRW), as --noise-id.
    edf_model: "sampled" (phase point-sampled from rate samples) or "stable32".
    units: unit of the samples. rate: rad/s (default), deg/s, deg/h, arcsec/s, urad/s,
        mrad/s or "1" (dimensionless); angle: rad (default), deg, arcsec, urad, or "s"
        (phase of dimensionless data; "1" means the same).
    output_units: rate unit to report deviations in (e.g. "deg/h"); TDEV goes to the angle
        unit it integrates to (deg/h -> deg). Default: the record's own.
    threads: worker threads of the estimator sums, 1..256; results are bit-identical.

    Returns {estimator name: AllanResult}, in the order asked. The GIL is released while
    computing. Raises InputError (key, value) for every broken rule.
    """
    curves = _gyronoise._allan(data, float(rate), input_kind, estimators, taus, float(confidence),
                               noise_id, edf_model, units or "", output_units or "", int(threads))
    return {c["estimator"]: AllanResult(c) for c in curves}
