// The sample vector, the minimum count and the assembled Record (record_samples.hpp).
#include "record_samples.hpp"

#include <cstdint>
#include <utility>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/system_memory.hpp"
#include "input_text.hpp"

namespace gyronoise::io::detail {
namespace {

// The estimators' minimums in samples of this kind ("adev 6, oadev 5, ...").
std::string estimator_minimums(SampleKind kind) {
  std::string out;
  for (const auto e : analysis::kAllEstimators)
    out += (out.empty() ? "" : ", ") + std::string(analysis::name(e)) + " " +
           std::to_string(analysis::minimum_phase_points(e) - (kind == SampleKind::rate ? 1 : 0));
  return out;
}

}  // namespace

// For large records the pages are marked for transparent huge pages before first use:
// on virtual machines a 4 KiB page fault can cost ~15 us, so faulting in an 80 MB
// vector page by page took 0.35 s where 2 MiB pages take 0.02 s (measured here).
std::vector<double> sample_vector(std::size_t capacity, const std::string& source) {
  check_memory_for(capacity * sizeof(double), "the " + std::to_string(capacity) + " samples", source);
  std::vector<double> v;
  v.reserve(capacity);
  system::advise_huge_pages(v.data(), capacity * sizeof(double));  // advice only
  return v;
}

void check_sample_count(std::size_t n, SampleKind kind, const std::string& source) {
  const bool rate = kind == SampleKind::rate;
  const std::size_t needed = rate ? 2 : 3;
  if (n < needed)
    throw InputError(std::string("too few samples: a ") + (rate ? "rate" : "angle") + " record needs at least " +
                         std::to_string(needed) + " samples (this record has " + std::to_string(n) +
                         "); the estimators need " + estimator_minimums(kind),
                     {.source = source});
}

Record assemble(std::vector<double> values, double tau0, const units::Unit& unit,
                const RecordReadOptions& options, RecordInfo info) {
  Record record;
  record.series.values = std::move(values);
  record.series.sample_interval_s = tau0;
  record.series.kind = options.kind;
  record.series.unit = unit;
  record.series.name = info.data_column;
  record.info = std::move(info);
  return record;
}

}  // namespace gyronoise::io::detail
