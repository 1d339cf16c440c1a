#include "arrays.hpp"

#include <cmath>
#include <limits>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::python {
namespace {

/// The first index whose value is not finite, or values.size(). The common case (all
/// finite) is one vectorisable pass: |v| <= DBL_MAX fails for NaN and both infinities.
std::size_t first_non_finite(std::span<const double> values) {
  constexpr double kMax = std::numeric_limits<double>::max();
  constexpr std::size_t kBlock = 4096;
  for (std::size_t begin = 0; begin < values.size(); begin += kBlock) {
    const std::size_t end = std::min(values.size(), begin + kBlock);
    bool bad = false;
    for (std::size_t i = begin; i < end; ++i) bad |= !(std::fabs(values[i]) <= kMax);
    if (!bad) continue;
    for (std::size_t i = begin; i < end; ++i)
      if (!(std::fabs(values[i]) <= kMax)) return i;
  }
  return values.size();
}

py::array as_ndarray(const py::handle& data, const std::string& key) {
  if (py::isinstance<py::array>(data)) return py::reinterpret_borrow<py::array>(data);
  if (py::isinstance<py::str>(data) || py::isinstance<py::bytes>(data))
    throw InputError("expected a 1-D array of real numbers, not a string", {.key = key});
  try {
    return py::module_::import("numpy").attr("asarray")(data);
  } catch (const py::error_already_set& e) {
    throw InputError("expected a 1-D array of real numbers: " + std::string(e.what()), {.key = key});
  }
}

}  // namespace

Samples samples_from(const py::handle& data, const std::string& key) {
  const bool given_an_array = py::isinstance<py::array>(data);
  const py::array array = as_ndarray(data, key);
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError("expected real numbers (a float or integer dtype), not dtype " +
                         std::string(py::str(array.dtype())),
                     {.key = key});
  if (array.ndim() != 1)
    throw InputError("expected a 1-D array, not " + std::to_string(array.ndim()) + "-D", {.key = key});
  if (array.size() == 0) throw InputError("expected at least one sample, the array is empty", {.key = key});
  Samples s;
  const bool in_place = py::isinstance<py::array_t<double, py::array::c_style>>(array) &&
                        (array.flags() & py::array::c_style) != 0;
  s.owner = in_place ? py::reinterpret_borrow<Samples::Array>(array) : Samples::Array::ensure(array);
  if (!s.owner) throw InputError("cannot be read as float64", {.key = key});
  s.converted = !in_place || !given_an_array;
  s.values = {s.owner.data(), static_cast<std::size_t>(s.owner.size())};
  const std::size_t bad = first_non_finite(s.values);
  if (bad != s.values.size())
    throw InputError("every sample must be finite; index " + std::to_string(bad) + " is not",
                     {.key = key, .value = text::number(s.values[bad])});
  return s;
}

py::array_t<double> to_array(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<std::int64_t> to_int_array(const std::vector<std::int64_t>& values) {
  py::array_t<std::int64_t> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace gyronoise::python
