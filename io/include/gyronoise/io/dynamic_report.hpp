#pragma once
// Output formats of a dynamic validation study (validation/dynamic_study.hpp):
//  * results.json: every statistic in SI (times in s), the options, the reference edges
//    and, when kept, each trial's detected edges. Deterministic: the same study gives the
//    same bytes for any thread count; the wall times are left out of it (they are not).
//    Format "gyronoise-dynamic-results", version 1 (docs/dynamic-validation.md).
//  * timing.json: the wall time of each method (mean, median, max per trial) and of the
//    study, apart because it changes from run to run.
//  * report.md: the seed paper's Table 2 (per burst edge, the detected start and end of
//    each method, the reference first, the time per method) and Table 3 (mean N, B, K per
//    DAVAR method against the truth, bias, RMSE, coverage; static stretches, bursts and
//    straddling windows apart), in conventional units.
#include <filesystem>
#include <string>

#include "gyronoise/validation/dynamic_study.hpp"

namespace gyronoise::io {

struct DynamicProvenance {
  std::string scenario_file;  ///< as given on the command line
  std::string command;        ///< the command line (report.md only: it names --threads)
};

std::string dynamic_results_json(const validation::DynamicStudyResult& result, const DynamicProvenance& provenance = {});
std::string dynamic_timing_json(const validation::DynamicStudyResult& result);
std::string dynamic_report_markdown(const validation::DynamicStudyResult& result,
                                    const DynamicProvenance& provenance = {});
/// The tables alone (what `gyronoise validate` prints for a dynamic study), markdown.
std::string dynamic_summary_markdown(const validation::DynamicStudyResult& result);

/// Creates `directory` if needed and writes results.json, timing.json and report.md in
/// it, each atomically (io/atomic_file.hpp). Throws InputError naming the path.
void write_dynamic_outputs(const std::filesystem::path& directory, const validation::DynamicStudyResult& result,
                           const DynamicProvenance& provenance = {});
/// The checks of write_dynamic_outputs that need no result, for before the study.
void check_dynamic_outputs(const std::filesystem::path& directory);

}  // namespace gyronoise::io
