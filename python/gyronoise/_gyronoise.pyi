"""Type stubs of the extension gyronoise._gyronoise (python/src/bind_*.cpp).

The public API is the package ``gyronoise`` (python/gyronoise/__init__.py), whose
functions wrap these; units and rules are in their docstrings. Every function raises
InputError (a ValueError) for a broken rule.
"""
from typing import Any, Optional, Sequence, Union, Callable

import numpy as np
import numpy.typing as npt

__version__: str

class InputError(ValueError):
    """An input broke one of gyronoise's rules."""
    key: str      # the argument or YAML key, e.g. "data", "taus", "axes[0].noise.N"
    value: str    # the offending value as text ("" when none)
    source: str   # a file, "scenario_text", "scenario_dict", "array" or "" when none
    line: int     # 1-based line in source, 0 when none
    rule: str     # what was broken

def _samples_address(data: npt.ArrayLike) -> tuple[int, bool]:
    """(address of the float64 buffer the engine reads, whether it is a copy)."""

def _allan(data: npt.ArrayLike, rate: float, input_kind: str, estimators: Union[str, Sequence[str]],
           taus: Union[str, Sequence[float], npt.NDArray[np.float64]], confidence: float,
           noise_id: Union[str, int], edf_model: str, units: str, output_units: str,
           threads: int) -> list[dict[str, Any]]:
    """Curves as dicts: estimator, unit, tau0_s (s), n_phase_points, and the arrays tau_s (s),
    m, n, deviation, ci_low, ci_high (in unit), edf, alpha."""

def _deviations(data: npt.ArrayLike, rate: float, input_kind: str, estimator: str,
                taus: Union[str, Sequence[float], npt.NDArray[np.float64]], units: str,
                threads: int) -> dict[str, Any]:
    """One estimator without intervals: estimator, unit, and the arrays tau_s (s), m, n,
    deviation (in unit)."""

def _fit_record(data: npt.ArrayLike, rate: float, input_kind: str, units: str, estimator: str,
                taus: Union[str, Sequence[float]], noise_id: Union[str, int], method: str, terms: str,
                confidence: float, selection_z: float, ramp_model: str, tau_correlation: str,
                cross_check: bool, threads: int) -> dict[str, Optional[str]]:
    """The texts of a record's fit: json (`gyronoise fit --output json`: coefficients in
    conventional units and SI), kalibr / kalibr_bound (`--kalibr` without / with
    --kalibr-allow-unresolved) or kalibr_error / kalibr_bound_error (why it is refused)."""

def _fit_curve(csv: str, unit: str, estimator: str, duration: Optional[float], tau0: Optional[float],
               method: str, terms: str, confidence: float, selection_z: float, ramp_model: str,
               tau_correlation: str, cross_check: bool) -> dict[str, Optional[str]]:
    """As _fit_record, for a curve given as CSV text (io/curve_reader.hpp's columns: tau_s,
    deviation, n, edf, m; deviation in `unit`)."""

def _simulate(kind: str, text: str, seed: Optional[int], duration: Optional[float], units: str,
              threads: int) -> dict[str, Any]:
    """kind "path" | "yaml" | "dict" (text: file name, YAML or JSON). Returns samples
    ({axis: float64 array in units}), truth_json (truth.json text), rate (Hz), unit."""

def _validate(kind: str, text: str, trials: int, threads: int, seed: Optional[int], methods: str,
              duration: Optional[float], estimator: str, taus: Union[str, Sequence[float]], terms: str,
              axis: str, confidence: float, reweight: int, selection_z: float, misfit_p: float,
              ramp_model: str, tau_correlation: str, keep_trials: bool, step: float, track_step: float,
              tracks: bool, progress: Optional[Callable[[int, int], Any]]) -> str:
    """The results.json text of a Monte Carlo study (static or dynamic)."""

def _davar(data: npt.ArrayLike, rate: float, window: Union[int, str], step: Union[int, str], placement: str,
           input_kind: str, estimator: str, taus: Union[str, Sequence[float]], confidence: float,
           noise_id: Union[str, int], edf_model: str, units: str, output_units: str, threads: int,
           index: str, pid: Union[None, str, Sequence[float]], set_point: Optional[float],
           window_bounds: Union[None, str, Sequence[Union[int, str]]], initial_window: Union[None, int, str],
           tracks: str, track_confidence: float) -> dict[str, Any]:
    """A DAVAR surface over fixed windows or window="adaptive" (PID-DAVAR): estimator, unit,
    tau0_s (s), step_samples, window_rule, index_name; per window window_t_s (s),
    window_start, window_samples, index; per point window, t_s (s), tau_s (s), m, n,
    deviation, ci_low, ci_high (in unit), edf, alpha; tracks (None, or confidence, window_s
    (s), fit_ok, chi2_per_dof, terms: {name: {unit, value, ci_low, ci_high (conventional
    unit), present, resolved}}). tracks "default" is the CLI's (N,B,K; none for ohdev)."""

def _changes(data: npt.ArrayLike, rate: float, t0: float, method: str, cost: str, penalty: Union[str, float],
             min_segment: int, block: int, confidence: float, max_changes: int, refine_transitions: bool,
             max_transition: float) -> dict[str, Any]:
    """Penalised segmentation: change_samples; per edge time_s, ci_low_s, ci_high_s (s),
    direction ("onset" | "rest"), contrast; penalty, cost."""
