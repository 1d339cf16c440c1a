#pragma once
// Allan curves to and from Python: a curve becomes a dict of NumPy arrays (tau_s, m, n,
// deviation, ci_low, ci_high, edf, alpha) plus its estimator, unit, tau0_s and
// n_phase_points, the form gyronoise.AllanResult wraps; and back, for a fit on a curve.
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "gyronoise/analysis/allan.hpp"

namespace gyronoise::python {

namespace py = pybind11;

/// The curve as a dict; `unit` is the symbol its deviations are in.
py::dict curve_dict(const analysis::AllanCurve& curve, const std::string& unit);

}  // namespace gyronoise::python
