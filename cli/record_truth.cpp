#include "record_truth.hpp"

#include <cmath>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::cli {

std::string truth_axis(const io::TruthFile& file, const LoadedRecord& record, const std::string& truth_path) {
  const std::string& column = record.record.info.data_column;
  if (file.record)
    for (const auto& f : file.record->files)
      if (f.column == column) return f.axis;
  if (file.truth.axes.size() == 1) return file.truth.axes.front().name;
  for (const auto& a : file.truth.axes)
    if (a.name == column) return a.name;
  std::string names;
  for (const auto& a : file.truth.axes) names += (names.empty() ? "" : ", ") + a.name;
  throw InputError("no axis of the truth is the record's column '" + column + "' (axes: " + names + ")",
                   {.source = truth_path, .key = "axes"});
}

void check_truth_matches(const simulator::Truth& truth, const LoadedRecord& record, bool stretch_cut,
                         const std::string& truth_path) {
  const double tau0 = record.series().sample_interval_s;
  if (!(std::abs(truth.sample_rate_hz * tau0 - 1.0) <= 1e-9))
    throw InputError("does not match the record's sample rate " + text::number(1.0 / tau0, 10) + " Hz (" +
                         record.source() + ")",
                     {.source = truth_path, .key = "sample_rate_hz", .value = text::number(truth.sample_rate_hz, 10)});
  const double start = static_cast<double>(record.first_sample) * tau0;
  const double end = start + static_cast<double>(record.series().values.size()) * tau0;
  const bool matches =
      stretch_cut ? end <= truth.duration_s + 1.01 * tau0 : std::abs(end - truth.duration_s) <= 1.01 * tau0;
  if (!matches)
    throw InputError("does not match the record (" + record.source() + "), " + text::number(end, 10) + " s long" +
                         (stretch_cut ? " up to the end of the analysed stretch" : ""),
                     {.source = truth_path, .key = "duration_s", .value = text::number(truth.duration_s, 10)});
}

}  // namespace gyronoise::cli
