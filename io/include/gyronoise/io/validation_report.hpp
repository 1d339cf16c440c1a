#pragma once
// Output formats of a Monte Carlo validation study (gyronoise::validation):
//  * results.json: every summary statistic in SI, the options, the truth and (when
//    kept) each trial's estimates. Deterministic: the same result gives the same bytes,
//    so a study run with 1 or 2 threads writes identical files. Format
//    "gyronoise-validation-results", version 1 (keys documented in docs/validation.md).
//  * report.md: the tables for a reader, in conventional units (deg/sqrt(h), deg/h,
//    deg/h/sqrt(h), arcsec, deg/h^2), one per method in the layout of the seed paper's
//    Table 3 (truth in the first row, the coefficients as columns), plus the method
//    comparison against the targets of docs/validation.md and the resolvability criterion.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/validation/monte_carlo.hpp"

namespace gyronoise::io {

/// Where a study came from, for the report (not part of the statistics).
struct ValidationProvenance {
  std::string scenario_file;  ///< as given on the command line; written to both files
  std::string command;        ///< the command line that made it; report.md only (it names --threads)
};

std::string validation_results_json(const validation::ValidationResult& result,
                                    const ValidationProvenance& provenance = {});
std::string validation_report_markdown(const validation::ValidationResult& result,
                                       const ValidationProvenance& provenance = {});
/// The tables alone (what `gyronoise validate` prints on stdout), markdown.
std::string validation_summary_markdown(const validation::ValidationResult& result);

/// Creates `directory` if needed and writes directory/results.json and
/// directory/report.md, each atomically (io::AtomicFile). Throws InputError naming
/// the path on failure.
void write_validation_outputs(const std::filesystem::path& directory, const validation::ValidationResult& result,
                              const ValidationProvenance& provenance = {});

/// The checks of write_validation_outputs that need no result, for before the study:
/// `directory`, if it exists, is a directory, and results.json and report.md in it are
/// acceptable outputs (io/output_target.hpp). Throws InputError naming the path.
void check_validation_outputs(const std::filesystem::path& directory);

/// One scored coefficient as recorded in a results.json (SI).
struct RecordedCoefficient {
  std::string method;
  NoiseTerm term = NoiseTerm::N;
  double truth = 0.0;
  long trials = 0;
  long estimates = 0;
  long intervals = 0;
  long covered = 0;
  std::optional<double> rmse;
  std::optional<double> rmse_standard_error;
  std::optional<double> coverage;
};

/// One method's estimate of one coefficient in one recorded trial (SI).
struct RecordedEstimate {
  bool estimated = false;
  double value = 0.0;
  bool has_interval = false;
  double ci_low = 0.0;
  double ci_high = 0.0;
};

/// One recorded trial: its seed and, per method name, the estimates indexed by NoiseTerm.
struct RecordedTrial {
  long index = 0;
  std::uint64_t seed = 0;
  std::vector<std::pair<std::string, std::array<RecordedEstimate, 5>>> methods;
  const std::array<RecordedEstimate, 5>* find(std::string_view method) const;  ///< nullptr if absent
};

/// The parts of a results.json that a regression test compares against.
struct RecordedValidation {
  std::string scenario_name;
  std::string generator_version;
  long trials = 0;
  std::uint64_t seed = 0;
  double duration_s = 0.0;                   ///< s, as simulated
  std::optional<double> duration_override_s;  ///< s, the study's --duration (nullopt: the scenario's)
  std::string estimator;
  std::string tau_grid;
  std::string terms;
  double confidence = 0.0;
  int max_reweight_iterations = 0;
  double selection_z = 1.0;              ///< automatic terms' threshold
  bool tau_correlation_modelled = true;  ///< the fit's TauCorrelation
  std::string ramp_model = "rw-fm";      ///< the fit's RampModel (analysis::name)
  double misfit_p_value = 0.01;          ///< the fit's misfit_p_value
  std::vector<std::string> methods;
  std::vector<RecordedCoefficient> coefficients;
  std::vector<RecordedTrial> trial_records;  ///< in trial order; empty when written with keep_trials = false
  /// nullptr when the method or term is not recorded.
  const RecordedCoefficient* find(std::string_view method, NoiseTerm term) const;
};

/// Reads a results.json written by validation_results_json. Throws InputError naming
/// the file and the key when it is missing, malformed or of another format.
RecordedValidation read_validation_results(const std::filesystem::path& path);

}  // namespace gyronoise::io
