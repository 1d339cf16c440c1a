#pragma once
// NumPy arrays in and out of the extension.
//
// Input: any 1-D array-like of real numbers. A float64 C-contiguous ndarray is read in
// place (its buffer, no copy); any other real dtype, a list or a tuple is converted once
// to a float64 array. Refused with an InputError naming the key: not 1-D, empty, a dtype
// that is not a real number (object, str, bool, complex), a NaN or an infinity (the index
// of the first is named). Output: a new float64 (or int64) array owning a copy of a
// result vector.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace gyronoise::python {

namespace py = pybind11;

/// Samples held by a NumPy array: `values` views `owner`'s buffer, valid while owner lives
/// (it is kept here, so the view outlives no array even with the GIL released).
struct Samples {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array owner;
  std::span<const double> values;
  bool converted = false;  ///< true when a float64 copy had to be made
};

/// Reads `data` as described above; `key` names it in errors ("data", "tau", ...).
Samples samples_from(const py::handle& data, const std::string& key);

py::array_t<double> to_array(const std::vector<double>& values);
py::array_t<std::int64_t> to_int_array(const std::vector<std::int64_t>& values);

}  // namespace gyronoise::python
