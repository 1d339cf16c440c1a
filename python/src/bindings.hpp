#pragma once
// The extension gyronoise._gyronoise: one bind_<area>.cpp per area of the library, each
// adding its functions to the module (module.cpp calls them in this order). The public
// Python API wraps them in python/gyronoise/__init__.py; docs in its docstrings and
// python/gyronoise/_gyronoise.pyi.
#include <pybind11/pybind11.h>

namespace gyronoise::python {

namespace py = pybind11;

void bind_errors(py::module_& m);    ///< gyronoise.InputError and the translation of the library's
void bind_allan(py::module_& m);     ///< _allan: Allan-family curves of an array
void bind_fit(py::module_& m);       ///< _fit_record, _fit_curve: noise coefficients
void bind_simulate(py::module_& m);  ///< _simulate: a scenario's record and truth
void bind_validate(py::module_& m);  ///< _validate: a Monte Carlo study's results.json
void bind_davar(py::module_& m);     ///< _davar: a fixed-window DAVAR surface
void bind_changes(py::module_& m);   ///< _changes: changes of a record by penalised segmentation

}  // namespace gyronoise::python
