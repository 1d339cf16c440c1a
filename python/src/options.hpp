#pragma once
// The arguments shared by the module's functions, turned into the library's options
// with the same rules as the CLI's options of the same name (`gyronoise allan --help`):
// a bad value throws InputError naming the Python argument (key) and the value.
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "arrays.hpp"
#include "gyronoise/analysis/allan.hpp"
#include "gyronoise/core/time_series.hpp"
#include "gyronoise/core/units.hpp"

namespace gyronoise::python {

namespace py = pybind11;

/// A record handed over as an array: its samples (read in place when possible), sample
/// interval, kind and unit.
struct ArrayRecord {
  Samples samples;
  double tau0_s = 1.0;
  SampleKind kind = SampleKind::rate;
  units::Unit unit{"rad/s", units::Dimension::rate, 1.0};
  /// The unit of the record's phase per second (TimeSeries::rate_unit's rule).
  const units::Unit& rate_unit() const;
};

/// data, rate (Hz, in (0, 1e9] as `--rate`), input_kind ("rate" or "angle") and units
/// (a sample unit of that kind; "" = rad/s or rad; "1" for angle data means "s").
ArrayRecord array_record(const py::handle& data, double rate_hz, const std::string& input_kind,
                         const std::string& units);

/// The record's phase (analysis/phase.hpp): the variation check, then phase_from_rate or
/// phase_from_angle. Call with the GIL released: it touches no Python object.
std::vector<double> record_phase(const ArrayRecord& record);

/// Throws InputError when the record is too short for estimator e (check_record_length's rule).
void check_length(analysis::Estimator e, const ArrayRecord& record);

/// `taus`: a grid name ("octave", "decade", "all", "log:K") or a sequence of taus in s.
/// A sequence is written with 17 significant digits (exact) and parsed by TauGrid::parse,
/// so both forms obey the one rule of `--taus`. tau_grid_text: that text, unparsed.
analysis::TauGrid tau_grid(const py::handle& taus);
std::string tau_grid_text(const py::handle& taus);

/// noise_id: "auto", "stable32" or an integer alpha in -4..2 (the CLI's --noise-id).
analysis::NoiseIdPolicy noise_id(const py::handle& value);

/// edf_model: "sampled" or "stable32".
analysis::EdfModel edf_model(const std::string& text);

/// The estimators: one name or a sequence of names (adev, oadev, ...), no duplicates.
std::vector<analysis::Estimator> estimators(const py::handle& value);

/// Allan options from the shared arguments (validated).
analysis::AllanOptions allan_options(const py::handle& taus, double confidence, const py::handle& noise,
                                     const std::string& edf, int threads);

/// A choice among fixed words, else InputError naming key, value and the choices.
std::string choice(const std::string& value, const std::string& key, const std::vector<std::string>& choices);

}  // namespace gyronoise::python
