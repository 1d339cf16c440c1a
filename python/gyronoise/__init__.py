"""gyronoise from Python: the engine of the ``gyronoise`` CLI on NumPy arrays.

Functions (SI inside: rad, s; each docstring states its units):

* :func:`allan` -- Allan-family deviations with confidence intervals (``gyronoise allan``).
* :func:`deviations` -- one estimator's deviations alone, without intervals (the fast path).
* :func:`fit` -- noise coefficients Q, N, B, K, R with intervals, of a record or a curve
  (``gyronoise fit``).
* :func:`simulate` -- a scenario's record and its truth (``gyronoise simulate``).
* :func:`validate` -- a Monte Carlo study of the fit methods against the truth
  (``gyronoise validate``), with a progress callback.
* :func:`davar` -- the dynamic Allan variance over fixed or PID-adaptive windows, with
  coefficient tracks (``gyronoise davar``).
* :func:`changes` -- where a record's noise changes, by penalised segmentation (PELT).

Errors: every rule an input breaks raises :class:`InputError` (a ``ValueError``) with
``key`` (the argument) and ``value``; no result holds a NaN.
Build and install: README.md, "Python module".
"""
from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Optional, Union

import numpy as np

from . import _gyronoise
from ._gyronoise import InputError

__version__ = _gyronoise.__version__

__all__ = ["AllanResult", "Changes", "Coefficient", "CoefficientTrack", "DavarResult", "Deviations", "FitResult", "InputError",
           "Simulation", "allan", "changes", "davar", "deviations", "fit", "simulate", "validate", "Tracks", "__version__"]

Taus = Union[str, Sequence[float], np.ndarray]


def _input_error(key: str, rule: str, value: str = "") -> InputError:
    """An InputError raised by the Python side, worded as the library words its own."""
    error = InputError(f"'{key}': " + (f"value '{value}': " if value else "") + rule)
    error.key, error.value, error.rule = key, value, rule
    return error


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
        comma-separated string or a sequence (a repeated name counts once).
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
    computing. Raises InputError (key, value) for every broken rule. Of the CLI's options,
    the file's (--format, --column, --time-column, ...) have no meaning for an array,
    --start/--end are a slice, and --plot is matplotlib's (tau_s, deviation, ci_low, ci_high).
    """
    curves = _gyronoise._allan(data, float(rate), input_kind, estimators, taus, float(confidence),
                               noise_id, edf_model, units or "", output_units or "", int(threads))
    return {c["estimator"]: AllanResult(c) for c in curves}


class Deviations:
    """One estimator's deviations without intervals (:func:`deviations`): NumPy arrays
    ``tau_s`` (s), ``m``, ``n`` (terms averaged), ``deviation`` (in ``unit``), and
    ``estimator``, ``unit``."""

    __slots__ = ("estimator", "unit", "tau_s", "m", "n", "deviation")

    def __init__(self, fields: dict[str, Any]) -> None:
        for name in self.__slots__:
            setattr(self, name, fields[name])

    def __len__(self) -> int:
        return len(self.tau_s)

    def __repr__(self) -> str:
        return f"Deviations(estimator={self.estimator!r}, unit={self.unit!r}, points={len(self)})"


def deviations(data: Any, rate: float = 1.0, input_kind: str = "rate", estimator: str = "oadev",
               taus: Taus = "octave", units: Optional[str] = None, threads: int = 1) -> Deviations:
    """One estimator's deviations at the grid's taus, without noise identification, EDF or
    intervals: the fast path for callers that need none (e.g. allantools' functions).

    data, rate (Hz), input_kind, taus (the same grids and rules), units, threads: as for
    :func:`allan`; estimator: one name ("adev", "oadev", "mdev", "tdev", "hdev", "ohdev",
    "totdev"). The values are bit-identical to :func:`allan`'s ``deviation`` for the same
    call, in the record's own unit (TDEV in the angle unit it integrates to, e.g. rad for
    rad/s, s for dimensionless data). Returns :class:`Deviations`; the GIL is released.
    """
    return Deviations(_gyronoise._deviations(data, float(rate), input_kind, estimator, taus, units or "",
                                             int(threads)))


# ---- fit ------------------------------------------------------------------------------

class Coefficient:
    """One noise coefficient of a fit (an entry of ``gyronoise fit --output json``).

    term      "Q", "N", "B", "K" or "R"
    fitted    False: the term is not in the model (every other field is then None)
    value, ci_low, ci_high   in ``unit``, the conventional unit: Q arcsec, N deg/sqrt(h),
              B deg/h, K deg/h/sqrt(h), R deg/h^2; ci_low/ci_high None when the method
              gives no interval
    si_value, si_ci_low, si_ci_high   the same in ``si_unit`` (rad, rad/sqrt(s), rad/s,
              rad/s^1.5, rad/s^2)
    resolved  False: an automatic term kept with z < 2; [ci_low, ci_high] is then the
              one-sided bound [0, upper]
    z_score   a / se(a) of the squared coefficient (weighted methods), else None
    """

    __slots__ = ("term", "fitted", "value", "unit", "ci_low", "ci_high", "resolved", "si_value", "si_unit",
                 "si_ci_low", "si_ci_high", "z_score")

    def __init__(self, term: str, entry: Mapping[str, Any]) -> None:
        self.term = term
        for name in self.__slots__[1:]:
            setattr(self, name, entry.get(name))
        self.fitted = bool(entry.get("fitted", False))

    def __repr__(self) -> str:
        if not self.fitted:
            return f"Coefficient({self.term}: not fitted)"
        interval = "" if self.ci_low is None else f" [{self.ci_low:.5g}, {self.ci_high:.5g}]"
        return f"Coefficient({self.term} = {self.value:.5g}{interval} {self.unit})"


class FitResult:
    """A fit: ``coefficients`` maps each of "Q", "N", "B", "K", "R" to a :class:`Coefficient`;
    ``method``, ``confidence`` (of the intervals), ``quality`` (chi2, p_value, residuals, ...),
    ``warnings`` (text) and ``report`` (the whole ``gyronoise fit --output json`` dict);
    :meth:`kalibr_yaml` is ``gyronoise fit --kalibr``'s file."""

    __slots__ = ("report", "coefficients", "method", "confidence", "quality", "warnings", "_kalibr")

    def __init__(self, texts: dict[str, Any]) -> None:
        report = json.loads(texts["json"])
        self._kalibr = texts
        self.report = report
        self.coefficients = {t: Coefficient(t, e) for t, e in report["coefficients"].items()}
        self.method = report["method"]
        self.confidence = report["confidence"]
        self.quality = report["quality"]
        self.warnings = list(report.get("warnings", []))

    def __getitem__(self, term: str) -> Coefficient:
        return self.coefficients[term]

    def kalibr_yaml(self, allow_unresolved: bool = False) -> str:
        """The Kalibr / OpenVINS / VINS-Mono gyroscope noise YAML (``gyronoise fit --kalibr``):
        gyroscope_noise_density = N in rad/s/sqrt(Hz) and gyroscope_random_walk = K in
        rad/s^2/sqrt(Hz) (the rate random walk, never B). Raises InputError when N or K is
        not fitted, or unresolved (z < 2) unless ``allow_unresolved`` (then its one-sided
        upper bound is written, with a comment saying so)."""
        text, error = (("kalibr_bound", "kalibr_bound_error") if allow_unresolved else ("kalibr", "kalibr_error"))
        if self._kalibr[text] is None:
            raise _input_error("kalibr", self._kalibr[error])
        return self._kalibr[text]

    def __repr__(self) -> str:
        fitted = ", ".join(repr(c) for c in self.coefficients.values() if c.fitted)
        return f"FitResult(method={self.method!r}, {fitted})"


def _number(value: Any) -> str:
    """A float as text that reads back to the same double."""
    return repr(float(value))


def _curve_csv(tau: Any, deviation: Any, columns: Mapping[str, Any]) -> str:
    """The CSV text the curve reader takes (io/curve_reader.hpp), every number exact."""
    tau = np.asarray(tau, dtype=float).ravel()
    deviation = np.asarray(deviation, dtype=float).ravel()
    present = {k: np.asarray(v).ravel() for k, v in columns.items() if v is not None}
    for name, values in [("deviation", deviation)] + list(present.items()):
        if len(values) != len(tau):
            raise _input_error(name, f"has {len(values)} values, tau has {len(tau)}: every column needs one per tau")
    header = ["tau_s", "deviation"] + list(present)
    lines = [",".join(header)]
    for i in range(len(tau)):
        row = [_number(tau[i]), _number(deviation[i])]
        for name, values in present.items():
            row.append(str(int(values[i])) if name in ("n", "m", "alpha") else _number(values[i]))
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"


def fit(data: Any = None, rate: float = 1.0, *, tau: Any = None, deviation: Any = None, n: Any = None,
        edf: Any = None, m: Any = None, estimator: Optional[str] = None, input_kind: str = "rate",
        units: Optional[str] = None, taus: Taus = "octave", noise_id: Union[str, int] = "auto",
        method: str = "ceres", terms: Union[str, Sequence[str]] = "auto", confidence: float = 0.95,
        selection_z: float = 1.0, ramp_model: str = "rw-fm", tau_correlation: str = "modelled",
        cross_check: bool = False, duration: Optional[float] = None, tau0: Optional[float] = None,
        threads: int = 1) -> FitResult:
    """Noise coefficients Q, N, B, K, R with confidence intervals (``gyronoise fit``).

    Three inputs:
      * a record: ``fit(data, rate, ...)`` with data, rate, input_kind and units as in
        :func:`allan`; the curve is ``estimator`` ("oadev" default, or "adev") at ``taus``
        (at most 1000 points, log:K with K <= 100) with ``noise_id``; the weighted methods
        then take R from the record's rate trend;
      * an :class:`AllanResult` (of adev or oadev): ``fit(allan(y, 100)["oadev"])``;
      * arrays: ``fit(tau=..., deviation=..., units="deg/h", ...)`` with optional ``n``
        (terms per tau), ``edf``, ``m`` (averaging factors); the record length by ``n``
        or ``duration`` (s), tau0 by ``m`` or ``tau0`` (s), else the smallest tau.
    method: "ceres" (EDF-weighted LSQ in log-AVAR space, intervals; default), "nlopt"
        (the same objective searched globally), "slopes" (IEEE Std 952 read-off), "paper"
        (the seed paper's Eq. (9)), "unweighted" (log-AVAR LSQ); the last three give no
        intervals.
    terms: "auto" (a term is kept when z = a / se(a) of its squared coefficient reaches
        ``selection_z``) or a list of "Q", "N", "B", "K", "R".
    confidence: two-sided probability of each interval (and of the record's curve points).
    ramp_model: "rw-fm" (conservative) or "deterministic", a ramp's scatter in a curve's
        fit (a record's R comes from its trend instead, and its curve's fit carries no R);
        tau_correlation: "modelled" or "ignored"; cross_check: ceres also runs the NLopt
        search and warns on disagreement.
    A term the automatic selection keeps with z < 2 is unresolved: its interval is a
    one-sided upper bound and its value is corrected for the selection (its estimate in
    the weakly_supported note; docs/validation.md).

    Returns a :class:`FitResult`: each coefficient in its conventional unit (Q arcsec,
    N deg/sqrt(h), B deg/h, K deg/h/sqrt(h), R deg/h^2) and in SI (rad, rad/sqrt(s), rad/s,
    rad/s^1.5, rad/s^2). The GIL is released while fitting. Raises InputError for every broken rule.
    """
    terms_text = terms if isinstance(terms, str) else ",".join(terms)
    fit_args = (method, terms_text, float(confidence), float(selection_z), ramp_model, tau_correlation,
                bool(cross_check))
    if isinstance(data, AllanResult):
        if tau is not None or deviation is not None:
            raise _input_error("tau", "give a curve either as an AllanResult or as tau/deviation arrays, not both")
        csv = _curve_csv(data.tau_s, data.deviation, {"n": data.n, "edf": data.edf, "m": data.m})
        text = _gyronoise._fit_curve(csv, units or data.unit, estimator or data.estimator, duration,
                                     data.tau0_s if tau0 is None else float(tau0), *fit_args)
    elif tau is not None or deviation is not None:
        if data is not None:
            raise _input_error("data", "give a record or a curve (tau, deviation), not both")
        if tau is None or deviation is None:
            raise _input_error("tau" if tau is None else "deviation", "a curve needs both tau and deviation")
        csv = _curve_csv(tau, deviation, {"n": n, "edf": edf, "m": m})
        text = _gyronoise._fit_curve(csv, units or "", estimator or "oadev", duration, tau0, *fit_args)
    else:
        if data is None:
            raise _input_error("data", "give a record (data, rate), an AllanResult, or tau and deviation arrays")
        text = _gyronoise._fit_record(data, float(rate), input_kind, units or "", estimator or "oadev", taus,
                                      noise_id, *fit_args, int(threads))
    return FitResult(text)


# ---- simulate and validate ----------------------------------------------------------------

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _scenario_source(scenario: ScenarioLike) -> tuple[str, str]:
    """(kind, text) for the C++ reader: a path, YAML text, or a dict sent as JSON (which is YAML).

    A str is a file name when it holds no newline and names an existing file or ends in
    .yaml / .yml (a missing file is then reported as such); otherwise it is YAML text.
    """
    if isinstance(scenario, Mapping):
        return "dict", json.dumps(scenario, indent=2)
    if isinstance(scenario, os.PathLike):
        return "path", os.fspath(scenario)
    if isinstance(scenario, str):
        looks_like_path = "\n" not in scenario and (os.path.isfile(scenario) or
                                                    scenario.endswith((".yaml", ".yml")))
        return ("path", scenario) if looks_like_path else ("yaml", scenario)
    raise _input_error("scenario", f"expected a file path, YAML text or a dict, not {type(scenario).__name__}")


class Simulation:
    """A simulated record: ``samples`` maps each axis name to its rate samples (a float64
    array in ``unit``, rad/s by default), ``rate`` is the sample rate (Hz), ``truth`` the
    content of truth.json (docs/truth-format.md; its "record" entry, which describes files,
    is absent)."""

    __slots__ = ("samples", "truth", "rate", "unit")

    def __init__(self, fields: dict[str, Any]) -> None:
        self.samples = dict(fields["samples"])
        self.truth = json.loads(fields["truth_json"])
        self.rate = fields["rate"]
        self.unit = fields["unit"]

    def __repr__(self) -> str:
        axes = ", ".join(f"{k}: {len(v)}" for k, v in self.samples.items())
        return f"Simulation(rate={self.rate:g} Hz, unit={self.unit!r}, samples={{{axes}}})"


def simulate(scenario: ScenarioLike, seed: Optional[int] = None, duration: Optional[float] = None,
             units: Optional[str] = None, threads: int = 1) -> Simulation:
    """A scenario's record and its exact truth (``gyronoise simulate``), in memory.

    scenario: a file path, YAML text, or a dict of the same schema (scenarios/README.md).
    seed: overrides the scenario's seed (an int in [0, 2^64)); duration: overrides its
        length, s. units: rate unit of the samples (rad/s default, deg/s, deg/h, ...).
    threads: 1..256; the samples are bit-identical for any value and to the data
        ``gyronoise simulate`` writes for the same scenario and seed (in rad/s, f64).
    Returns a :class:`Simulation`. The GIL is released while generating.
    """
    kind, text = _scenario_source(scenario)
    return Simulation(_gyronoise._simulate(kind, text, seed, None if duration is None else float(duration),
                                           units or "", int(threads)))


def validate(scenario: ScenarioLike, trials: int = 100, seed: Optional[int] = None,
             methods: Union[str, Sequence[str]] = "all", duration: Optional[float] = None,
             estimator: str = "oadev", taus: Taus = "octave", terms: Union[str, Sequence[str]] = "auto",
             axis: Optional[str] = None, confidence: float = 0.95, reweight: int = 5,
             selection_z: float = 1.0, misfit_p: float = 0.01, ramp_model: str = "rw-fm",
             tau_correlation: str = "modelled", keep_trials: bool = True, step: float = 0.1,
             track_step: float = 1.0, tracks: bool = True,
             progress: Optional[Callable[[int, int], Any]] = None, threads: int = 1) -> dict[str, Any]:
    """A Monte Carlo study against the simulator's truth (``gyronoise validate``).

    scenario: as for :func:`simulate`. trials: 1..10^7; seed: the study's master seed
    (default the scenario's); duration: record length, s. A stationary scenario scores the
    fit ``methods`` ("all" or a list of ceres, nlopt, slopes, paper, unweighted) on the
    ``estimator`` curve at ``taus`` with ``terms`` ("auto", "truth" or a list), at
    ``confidence``, with ``reweight`` passes, ``selection_z``, ``misfit_p``, ``ramp_model``,
    ``tau_correlation`` as ``gyronoise fit``. A scenario with bursts or steps (or methods
    naming detectors: davar:L, davar:adaptive, pelt, binseg) runs the dynamic study with
    ``step`` and ``track_step`` (s) and ``tracks``. keep_trials: keep each trial's
    estimates. threads: 1..256, the result is the same for any value.
    progress: called as progress(done, total) after each trial (from a worker thread,
        never concurrently, holding the GIL only for the call); an exception it raises
        (or Ctrl-C) stops the study and is raised here.
    Returns the content of results.json (docs/validation.md, docs/dynamic-validation.md).
    """
    kind, text = _scenario_source(scenario)
    methods_text = methods if isinstance(methods, str) else ",".join(methods)
    terms_text = terms if isinstance(terms, str) else ",".join(terms)
    results = _gyronoise._validate(kind, text, int(trials), int(threads), seed, methods_text,
                                   None if duration is None else float(duration), estimator, taus, terms_text,
                                   axis or "", float(confidence), int(reweight), float(selection_z),
                                   float(misfit_p), ramp_model, tau_correlation, bool(keep_trials), float(step),
                                   float(track_step), bool(tracks), progress)
    return json.loads(results)


# ---- davar and changes --------------------------------------------------------------------

class CoefficientTrack:
    """One coefficient's track, one entry per window, in its conventional ``unit``
    (deg/sqrt(h) for N, deg/h for B, deg/h/sqrt(h) for K, ...; core/coefficients.hpp).

    ``value``, ``ci_low``, ``ci_high``: NumPy masked arrays, masked where the window has no
    estimate of the coefficient (outside its model, or the window's fit failed: the CLI's
    empty cell / JSON null), never NaN. ``resolved``: bool array, False where masked or
    where the window does not resolve the coefficient (z < 2: its interval is then the
    one-sided bound [0, ci_high], docs/davar-tracks.md).
    """

    __slots__ = ("name", "unit", "value", "ci_low", "ci_high", "resolved")

    def __init__(self, name: str, fields: dict[str, Any]) -> None:
        absent = np.asarray(fields["present"]) == 0
        self.name = name
        self.unit = fields["unit"]
        for key in ("value", "ci_low", "ci_high"):
            setattr(self, key, np.ma.MaskedArray(fields[key], mask=absent.copy()))
        self.resolved = np.asarray(fields["resolved"]) == 1

    def __repr__(self) -> str:
        return f"CoefficientTrack({self.name!r}, unit={self.unit!r}, resolved={int(self.resolved.sum())}/{len(self.resolved)})"


class Tracks:
    """Coefficient tracks of a :class:`DavarResult`: the weighted fit of each window's curve.

    ``t_s`` (s, the windows' analysis times), ``window_s`` (each window's length, s),
    ``confidence`` (two-sided probability of the intervals), ``fit_ok`` (bool per window),
    ``chi2_per_dof`` (masked where the fit failed), ``terms`` (the coefficient names, e.g.
    ["N", "B", "K"]); ``tracks["N"]`` (or ``tracks.N``) is a :class:`CoefficientTrack`.
    """

    __slots__ = ("t_s", "window_s", "confidence", "fit_ok", "chi2_per_dof", "terms", "_tracks")

    def __init__(self, t_s: np.ndarray, fields: dict[str, Any]) -> None:
        self.t_s = t_s
        self.window_s = fields["window_s"]
        self.confidence = fields["confidence"]
        self.fit_ok = np.asarray(fields["fit_ok"]) == 1
        self.chi2_per_dof = np.ma.MaskedArray(fields["chi2_per_dof"], mask=~self.fit_ok)
        self._tracks = {name: CoefficientTrack(name, track) for name, track in fields["terms"].items()}
        self.terms = list(self._tracks)

    def __getitem__(self, name: str) -> CoefficientTrack:
        return self._tracks[name]

    def __getattr__(self, name: str) -> CoefficientTrack:
        if name.startswith("_"):  # not set yet (copy, pickle): no recursion through _tracks
            raise AttributeError(name)
        try:
            return self._tracks[name]
        except KeyError:
            raise AttributeError(name) from None

    def __iter__(self):
        return iter(self._tracks.values())

    def __repr__(self) -> str:
        return f"Tracks(terms={self.terms}, windows={len(self.t_s)})"


class DavarResult:
    """A DAVAR surface in long form (one entry per window and tau), its window trace and
    its coefficient tracks.

    Per point (NumPy arrays): ``window`` (index of its window), ``t_s`` (its window's
    analysis time, s from the first sample), ``tau_s`` (s), ``m``, ``n`` (terms),
    ``deviation``, ``ci_low``, ``ci_high`` (in ``unit``), ``edf``, ``alpha``.
    Per window (the window trace): ``window_t_s`` (s), ``window_start`` (first phase
    point), ``window_samples`` (L), ``index`` (the fluctuation index ``index_name`` of the
    window: the PID law's input for adaptive windows, the same index of each fixed window).
    And ``estimator``, ``unit``, ``tau0_s`` (s), ``step_samples``, ``window_rule`` (how the
    windows were chosen, the CLI's text, with the adaptive law's resolved defaults), and
    ``tracks`` (a :class:`Tracks`, or None).
    :meth:`grid` gives a field as a 2-D array (windows x taus) when every window has the
    same taus (fixed windows; adaptive windows of different lengths have different grids).
    """

    __slots__ = ("estimator", "unit", "tau0_s", "step_samples", "window_t_s", "window_start", "window_samples",
                 "window", "t_s", "tau_s", "m", "n", "deviation", "ci_low", "ci_high", "edf", "alpha",
                 "index_name", "index", "window_rule", "tracks")

    def __init__(self, fields: dict[str, Any]) -> None:
        for name in self.__slots__:
            if name != "tracks":
                setattr(self, name, fields[name])
        self.tracks = Tracks(self.window_t_s, fields["tracks"]) if fields["tracks"] is not None else None

    def grid(self, field: str = "deviation") -> np.ndarray:
        """``field`` as a (windows, taus) array; raises ValueError unless the windows share one grid."""
        windows = len(self.window_t_s)
        values = np.asarray(getattr(self, field))
        if windows == 0 or len(values) % windows or np.any(np.bincount(self.window) != len(values) // windows):
            raise ValueError("the windows have different tau grids (adaptive windows); use the long form")
        return values.reshape(windows, -1)

    def __repr__(self) -> str:
        return (f"DavarResult(estimator={self.estimator!r}, unit={self.unit!r}, windows={len(self.window_t_s)}, "
                f"points={len(self.tau_s)}, tracks={None if self.tracks is None else self.tracks.terms})")


Length = Union[int, str]


def davar(data: Any, rate: float = 1.0, window: Length = "adaptive", step: Length = "auto",
          placement: str = "inside", input_kind: str = "rate", estimator: str = "oadev", taus: Taus = "octave",
          confidence: float = 0.683, noise_id: Union[str, int] = "auto", edf_model: str = "sampled",
          units: Optional[str] = None, output_units: Optional[str] = None, threads: int = 1,
          index: str = "noise-ratio", pid: Union[None, str, Sequence[float]] = None, set_point: Optional[float] = None,
          window_bounds: Union[None, str, Sequence[Length]] = None, initial_window: Optional[Length] = None,
          tracks: Optional[str] = None, track_confidence: float = 0.95) -> DavarResult:
    """The dynamic Allan variance of a record, its window trace and its coefficient tracks
    (``gyronoise davar``; every option named as the CLI's, with the CLI's defaults).

    data, rate (Hz), input_kind, units, output_units, taus, confidence, noise_id,
    edf_model, threads: as for :func:`allan` (each window's generated grid stops at
    floor(L / 3) samples; a listed tau must fit the shortest window).
    window: "adaptive" (the default, the CLI's: the seed paper's PID-DAVAR, the window
        shortens where the fluctuation index rises; docs/pid-davar.md), or a fixed window:
        an odd sample count (>= 5) or seconds as text ("30s": the nearest odd count,
        2 floor(T / (2 tau0)) + 1).
    step: samples (10) or seconds as text ("0.1s") between analysis times; "auto": fixed
        windows about 1000 analysis times over the record, adaptive windows the step the
        PID gains were tuned for (0.1 s).
    placement: "inside" (analysis times where the centred window fits) or "shifted"
        (the whole record, end windows moved inwards).
    estimator: "oadev" or "ohdev" (insensitive to a rate drift).
    index (--index): the fluctuation index of each window, "noise-ratio" (invariant to the
        gyro's bias and scale), "kurtosis" (the seed's Figure 6) or "paper" (its Eq. 26).
    Adaptive windows only (an InputError otherwise), each None = the CLI's tuned default:
    pid (--pid): gains (KP, KI, KD) or the text "KP,KI,KD", window samples per unit of the index;
    set_point (--set-point): the index value the law holds the window at (index units);
    window_bounds (--window-bounds): (MIN, MAX) lengths, or the text "MIN,MAX", each an odd
        sample count or seconds ("10s"); initial_window (--initial-window): L0, a length.
    tracks (--tracks): "N,B,K" (any list of Q, N, B, K, R), "auto" (terms chosen per
        window) or "none". None is the CLI's default: "N,B,K" (the seed's Figure 7) for
        oadev, "none" for ohdev (the five-term model is the Allan variance's; asking for
        tracks with ohdev is an InputError). track_confidence (--track-confidence): the
        two-sided probability of each coefficient's interval.
    Returns a :class:`DavarResult`. The GIL is released while computing. Bad options raise
    :class:`InputError` naming the argument (window, step, index, pid, set_point,
    window_bounds, initial_window, tracks, ...).
    """
    return DavarResult(_gyronoise._davar(data, float(rate), window, step, placement, input_kind, estimator, taus,
                                         float(confidence), noise_id, edf_model, units or "", output_units or "",
                                         int(threads), index, pid,
                                         None if set_point is None else float(set_point), window_bounds,
                                         initial_window, "default" if tracks is None else str(tracks),
                                         float(track_confidence)))


class Changes:
    """Changes found by :func:`changes`: ``change_samples`` (index of each new segment's
    first sample), per edge ``time_s``, ``ci_low_s``, ``ci_high_s`` (s on the record's time
    axis), ``direction`` ("onset": the noise rises, "rest": it falls) and ``contrast``
    (variance ratio after / before); ``penalty`` per change and the partition's ``cost``."""

    __slots__ = ("change_samples", "time_s", "ci_low_s", "ci_high_s", "direction", "contrast", "penalty", "cost")

    def __init__(self, fields: dict[str, Any]) -> None:
        for name in self.__slots__:
            setattr(self, name, fields[name])

    def __len__(self) -> int:
        return len(self.change_samples)

    def __repr__(self) -> str:
        edges = ", ".join(f"{d} at {t:.4g} s" for d, t in zip(self.direction, self.time_s))
        return f"Changes([{edges}])"


def changes(data: Any, rate: float = 1.0, method: str = "pelt", cost: str = "variance",
            penalty: Union[str, float] = "mbic", min_segment: int = 0, block: int = 0, confidence: float = 0.95,
            max_changes: int = 0, refine_transitions: bool = True, max_transition: float = 3.0,
            t0: float = 0.0) -> Changes:
    """Where the noise of a rate record changes: penalised segmentation (docs/changes.md).

    data: 1-D rate samples (as for :func:`allan`), rate: Hz; t0: time of the first sample, s.
    method: "pelt" (exact) or "binseg"; cost: "variance" (change in variance) or
        "mean_variance"; penalty: "mbic", "bic" or a number (per change).
    min_segment: shortest segment, analysed units (0 = 2); block: samples per block of
        short-block variances (0 = 10 for the variance cost, 1 for mean_variance).
    confidence: of each edge's interval; max_changes: binseg's limit (0 = none).
    refine_transitions: fit a ramp of width up to ``max_transition`` s at each change
        (the edge is its midpoint).
    Returns :class:`Changes`. The GIL is released while computing.
    """
    return Changes(_gyronoise._changes(data, float(rate), float(t0), method, cost, penalty, int(min_segment),
                                       int(block), float(confidence), int(max_changes), bool(refine_transitions),
                                       float(max_transition)))
