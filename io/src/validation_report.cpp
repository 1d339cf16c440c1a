#include "gyronoise/io/validation_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "gyronoise/analysis/estimators.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::io {
namespace {

using nlohmann::ordered_json;
using validation::CoefficientScore;
using validation::MethodScore;
using validation::ValidationResult;

constexpr const char* kFormat = "gyronoise-validation-results";
constexpr int kFormatVersion = 1;

ordered_json optional_number(const std::optional<double>& v) { return v ? ordered_json(*v) : ordered_json(nullptr); }

std::string tau_grid_text(const analysis::TauGrid& grid) {
  switch (grid.kind) {
    case analysis::TauGrid::Kind::octave: return "octave";
    case analysis::TauGrid::Kind::decade: return "decade";
    case analysis::TauGrid::Kind::all: return "all";
    case analysis::TauGrid::Kind::per_decade: return "log:" + std::to_string(grid.points_per_decade);
    case analysis::TauGrid::Kind::list: {
      std::string out;
      for (const double tau : grid.taus_s) {
        if (!out.empty()) out += ',';
        out += text::number(tau, 6);
      }
      return out;
    }
  }
  return "octave";
}

// ---- results.json ----------------------------------------------------------------

ordered_json options_json(const validation::ValidationOptions& o) {
  ordered_json methods = ordered_json::array();
  for (auto m : o.methods) methods.push_back(std::string(analysis::name(m)));
  return {{"trials", o.trials},
          {"seed", o.seed},
          {"trial_seeds", "splitmix64(seed, trial)"},
          {"methods", methods},
          {"estimator", std::string(analysis::name(o.estimator))},
          {"tau_grid", tau_grid_text(o.allan.taus)},
          {"confidence", o.fit.confidence},
          {"terms", o.terms.to_string()},
          {"max_reweight_iterations", o.fit.max_reweight_iterations},
          {"selection_z", o.fit.selection_z},
          {"ramp_model", std::string(analysis::name(o.fit.ramp_model))},
          {"misfit_p_value", o.fit.misfit_p_value},
          {"tau_correlation", o.fit.tau_correlation == analysis::TauCorrelation::modelled ? "modelled" : "ignored"},
          {"duration_override_s", o.duration_s ? ordered_json(*o.duration_s) : ordered_json(nullptr)},
          {"resolvability",
           {{"max_relative_rmse", o.resolvability.max_relative_rmse},
            {"max_failure_fraction", o.resolvability.max_failure_fraction}}}};
}

ordered_json truth_json(const ValidationResult& r) {
  ordered_json truth = ordered_json::object();
  for (NoiseTerm t : r.truth_terms)
    truth[std::string(symbol(t))] = {{"si", r.truth[t]},
                                     {"si_unit", std::string(si_unit_symbol(t))},
                                     {"conventional", to_conventional(t, r.truth[t])},
                                     {"conventional_unit", std::string(conventional_unit_symbol(t))}};
  return truth;
}

ordered_json coefficient_json(const CoefficientScore& s) {
  ordered_json coverage_ci = nullptr;
  if (s.coverage_ci_low && s.coverage_ci_high) coverage_ci = {*s.coverage_ci_low, *s.coverage_ci_high};
  return {{"term", std::string(symbol(s.term))},
          {"unit", std::string(si_unit_symbol(s.term))},
          {"truth", s.truth},
          {"trials", s.trials},
          {"estimates", s.estimates},
          {"failures", s.failures},
          {"mean", optional_number(s.mean)},
          {"bias", optional_number(s.bias)},
          {"standard_deviation", optional_number(s.standard_deviation)},
          {"mean_standard_error", optional_number(s.mean_standard_error)},
          {"rmse", optional_number(s.rmse)},
          {"rmse_standard_error", optional_number(s.rmse_standard_error)},
          {"relative_bias", optional_number(s.relative_bias)},
          {"relative_rmse", optional_number(s.relative_rmse)},
          {"median_relative_error", optional_number(s.median_relative_error)},
          {"intervals", s.intervals},
          {"covered", s.covered},
          {"coverage", optional_number(s.coverage)},
          {"coverage_standard_error", optional_number(s.coverage_standard_error)},
          {"coverage_clopper_pearson_95", coverage_ci},
          {"median_relative_interval_width", optional_number(s.median_relative_interval_width)},
          {"upper_bounds", s.bounds},
          {"upper_bounds_covered", s.bounds_covered},
          {"resolved", s.resolved}};
}

ordered_json method_json(const MethodScore& m) {
  ordered_json coefficients = ordered_json::array();
  for (const auto& c : m.coefficients) coefficients.push_back(coefficient_json(c));
  ordered_json spurious = ordered_json::object();
  for (NoiseTerm t : kAllTerms)
    if (m.spurious_terms[static_cast<std::size_t>(t)] > 0)
      spurious[std::string(symbol(t))] = m.spurious_terms[static_cast<std::size_t>(t)];
  return {{"method", std::string(analysis::name(m.method))},
          {"trials", m.trials},
          {"fit_errors", m.fit_errors},
          {"first_error", m.first_error.empty() ? ordered_json(nullptr) : ordered_json(m.first_error)},
          {"coefficients", coefficients},
          {"spurious_terms", spurious}};
}

ordered_json ranking_json(const ValidationResult& r) {
  ordered_json rankings = ordered_json::array();
  for (const auto& k : validation::rank_methods(r)) {
    rankings.push_back(
        {{"term", std::string(symbol(k.term))},
         {"resolved_by_any", k.resolved_by_any},
         {"lowest_rmse_method",
          k.lowest_rmse_method ? ordered_json(std::string(analysis::name(*k.lowest_rmse_method))) : ordered_json(nullptr)},
         {"lowest_rmse", optional_number(k.lowest_rmse)},
         {"ceres_rmse_ratio", optional_number(k.reference_rmse_ratio)},
         {"ceres_within_5_percent", k.reference_within_tolerance}});
  }
  return rankings;
}

ordered_json trials_json(const ValidationResult& r) {
  ordered_json trials = ordered_json::array();
  for (const auto& trial : r.trials) {
    ordered_json methods = ordered_json::object();
    for (std::size_t j = 0; j < trial.methods.size(); ++j) {
      const auto& outcome = trial.methods[j];
      ordered_json estimates = ordered_json::object();
      for (NoiseTerm t : kAllTerms) {
        const auto& e = outcome.terms[static_cast<std::size_t>(t)];
        if (!e.fitted) continue;
        ordered_json one = {{"value", e.value}};
        if (e.has_interval) one["interval"] = {e.ci_low, e.ci_high};
        estimates[std::string(symbol(t))] = one;
      }
      ordered_json m = {{"ok", outcome.fit_ok}, {"estimates", estimates}};
      if (!outcome.fit_ok) m["error"] = outcome.error;
      methods[std::string(analysis::name(r.options.methods[j]))] = m;
    }
    trials.push_back({{"trial", trial.index}, {"seed", trial.seed}, {"methods", methods}});
  }
  return trials;
}

// ---- report.md -------------------------------------------------------------------

std::string percent(double fraction) { return text::fixed(100.0 * fraction, 1) + " %"; }
std::string signed_percent(double fraction) { return text::fixed(100.0 * fraction, 1, text::Sign::always) + " %"; }
double conventional(NoiseTerm t, double si) { return to_conventional(t, si); }

std::string column_header(NoiseTerm t) {
  return std::string(symbol(t)) + " (" + std::string(conventional_unit_symbol(t)) + ")";
}

/// Appends " text |" (by appends: GCC 12 warns falsely on `" " + std::string&&`).
void add_cell(std::string& line, const std::string& text) {
  line += ' ';
  line += text;
  line += " |";
}

std::string table_header(const std::string& first, const std::vector<NoiseTerm>& terms) {
  std::string line = "| " + first + " |";
  std::string rule = "|---|";
  for (NoiseTerm t : terms) {
    add_cell(line, column_header(t));
    rule += "---:|";
  }
  return line + "\n" + rule + "\n";
}

/// A mean estimate as quoted in the tables: marked when the method does not resolve it.
std::string quoted_mean(const CoefficientScore& s) {
  if (!s.mean) return "no estimate";
  const std::string value = text::number(conventional(s.term, *s.mean), 4);
  return s.resolved ? value : "unresolved (" + value + ")";
}

using CellFormatter = std::string (*)(const CoefficientScore&);

std::string row(const std::string& label, const MethodScore& m, const std::vector<NoiseTerm>& terms,
                CellFormatter cell) {
  std::string line = "| " + label + " |";
  for (NoiseTerm t : terms) {
    const CoefficientScore* s = m.find(t);
    add_cell(line, s ? cell(*s) : std::string("-"));
  }
  return line + "\n";
}

std::string truth_row(const ValidationResult& r) {
  std::string line = "| Truth |";
  for (NoiseTerm t : r.truth_terms) add_cell(line, text::number(conventional(t, r.truth[t]), 4));
  return line + "\n";
}

std::string cell_bias(const CoefficientScore& s) {
  if (!s.bias) return "-";
  std::string text = text::number(conventional(s.term, *s.bias), 3, text::Sign::always) + " (" + signed_percent(*s.relative_bias) + ")";
  if (s.mean_standard_error) text += " ± " + text::number(conventional(s.term, *s.mean_standard_error), 4);
  return text;
}
std::string cell_rmse(const CoefficientScore& s) {
  if (!s.rmse) return "-";
  std::string text = text::number(conventional(s.term, *s.rmse), 4);
  if (s.rmse_standard_error) text += " ± " + text::number(conventional(s.term, *s.rmse_standard_error), 4);
  return text + " (" + percent(*s.relative_rmse) + ")";
}
std::string cell_median_error(const CoefficientScore& s) {
  return s.median_relative_error ? percent(*s.median_relative_error) : "-";
}
std::string cell_coverage(const CoefficientScore& s) {
  if (!s.coverage) return "no interval";
  return percent(*s.coverage) + " (" + std::to_string(s.covered) + "/" + std::to_string(s.intervals) + "; " +
         text::fixed(100.0 * *s.coverage_ci_low, 1) + "-" + text::fixed(100.0 * *s.coverage_ci_high, 1) + " %)";
}
std::string cell_bounds(const CoefficientScore& s) {
  if (!s.bound_coverage) return "-";
  return percent(*s.bound_coverage) + " (" + std::to_string(s.bounds_covered) + "/" + std::to_string(s.bounds) + ")";
}
std::string cell_width(const CoefficientScore& s) {
  return s.median_relative_interval_width ? percent(*s.median_relative_interval_width) : "-";
}
std::string cell_failures(const CoefficientScore& s) {
  return std::to_string(s.failures) + " / " + std::to_string(s.trials);
}
std::string cell_resolved(const CoefficientScore& s) { return s.resolved ? "yes" : "**no**"; }
std::string cell_relative_rmse(const CoefficientScore& s) {
  if (!s.relative_rmse) return "no estimate";
  return percent(*s.relative_rmse) + (s.resolved ? "" : " (unresolved)");
}

std::string confidence_label(const ValidationResult& r) { return text::number(100.0 * r.options.fit.confidence, 6) + " %"; }

std::string method_table(const ValidationResult& r, const MethodScore& m) {
  std::string out = "### " + std::string(analysis::name(m.method)) + "\n\n";
  out += table_header(std::string(analysis::name(m.method)), r.truth_terms);
  out += truth_row(r);
  out += row("Mean", m, r.truth_terms, quoted_mean);
  out += row("Bias (relative) ± MC s.e.", m, r.truth_terms, cell_bias);
  out += row("RMSE ± MC s.e. (relative)", m, r.truth_terms, cell_rmse);
  out += row("Median relative error", m, r.truth_terms, cell_median_error);
  out += row(confidence_label(r) + " coverage (covered/intervals; 95 % CP)", m, r.truth_terms, cell_coverage);
  if (std::any_of(m.coefficients.begin(), m.coefficients.end(), [](const CoefficientScore& c) { return c.bounds > 0; }))
    out += row("of which one-sided upper bounds (unresolved): truth <= bound", m, r.truth_terms, cell_bounds);
  out += row("Median interval width / truth", m, r.truth_terms, cell_width);
  out += row("Failures / trials", m, r.truth_terms, cell_failures);
  out += row("Resolved", m, r.truth_terms, cell_resolved);
  out += "\n";
  if (m.fit_errors > 0)
    out += "fit() failed in " + std::to_string(m.fit_errors) + " of " + std::to_string(m.trials) +
           " trials; first error: `" + m.first_error + "`\n\n";
  std::string spurious;
  for (NoiseTerm t : kAllTerms)
    if (m.spurious_terms[static_cast<std::size_t>(t)] > 0)
      spurious += (spurious.empty() ? "" : ", ") + std::string(symbol(t)) + " in " +
                  std::to_string(m.spurious_terms[static_cast<std::size_t>(t)]) + " trials";
  if (!spurious.empty()) out += "Terms absent from the truth but fitted: " + spurious + ".\n\n";
  return out;
}

/// One table over all methods in the seed's Table 3 layout (truth first, a row per method).
std::string overview_table(const ValidationResult& r, const std::string& title, CellFormatter cell) {
  std::string out = table_header(title, r.truth_terms) + truth_row(r);
  for (const auto& m : r.methods) out += row(std::string(analysis::name(m.method)), m, r.truth_terms, cell);
  return out + "\n";
}

std::string targets_table(const ValidationResult& r) {
  const MethodScore* ceres = r.find(analysis::FitMethod::ceres);
  std::string out =
      "| Coefficient | resolved by some method | lowest RMSE (method) | ceres RMSE / lowest | ceres within 5 % "
      "| ceres coverage | ceres coverage in [93 %, 97 %] |\n|---|---|---|---:|---|---:|---|\n";
  for (const auto& k : validation::rank_methods(r)) {
    const CoefficientScore* s = ceres ? ceres->find(k.term) : nullptr;
    out += "| " + column_header(k.term) + " | " + (k.resolved_by_any ? "yes" : "no") + " | ";
    out += k.lowest_rmse ? text::number(conventional(k.term, *k.lowest_rmse), 4) + " (" +
                               std::string(analysis::name(*k.lowest_rmse_method)) + ")"
                         : std::string("-");
    out += " | " + (k.reference_rmse_ratio ? text::fixed(*k.reference_rmse_ratio, 3) : std::string("-"));
    // The RMSE target applies only to coefficients that the record resolves.
    out += " | " + std::string(!k.resolved_by_any ? "n/a (unresolved)" : k.reference_within_tolerance ? "yes" : "**no**");
    out += " | " + (s && s->coverage ? percent(*s->coverage) : std::string("-"));
    const bool in_band = s && s->coverage && *s->coverage >= 0.93 && *s->coverage <= 0.97;
    out += " | " + std::string(!k.resolved_by_any ? "n/a (unresolved)" : in_band ? "yes" : "**no**") + " |\n";
  }
  return out + "\n";
}

std::string study_description(const ValidationResult& r, const ValidationProvenance& p) {
  const auto& o = r.options;
  std::string methods;
  for (auto m : o.methods) methods += (methods.empty() ? "" : ", ") + std::string(analysis::name(m));
  std::string out;
  out += "- Scenario: `" + r.scenario_name + "`" + (p.scenario_file.empty() ? "" : " (" + p.scenario_file + ")") +
         (r.scenario_description.empty() ? "" : ": " + r.scenario_description) + "\n";
  out += "- Axis `" + r.axis_name + "`, " + text::number(r.sample_rate_hz, 4) + " Hz, " + text::number(r.duration_s, 4) + " s (" +
         std::to_string(r.samples_per_trial) + " samples per trial), flicker generator " + r.flicker_method +
         ", simulator " + r.generator_version + "\n";
  out += "- " + std::to_string(o.trials) + " trials, master seed " + std::to_string(o.seed) +
         " (trial t simulates with seed splitmix64(seed, t))\n";
  out += "- Curve: " + std::string(analysis::name(o.estimator)) + ", " + tau_grid_text(o.allan.taus) + " taus (" +
         std::to_string(r.taus_s.size()) + " points, " + (r.taus_s.empty() ? "-" : text::number(r.taus_s.front(), 4)) +
         " s to " + (r.taus_s.empty() ? "-" : text::number(r.taus_s.back(), 4)) + " s)\n";
  out += "- Fit: methods " + methods + "; model terms " + o.terms.to_string() + "; intervals at " +
         confidence_label(r) + "; up to " + std::to_string(o.fit.max_reweight_iterations) +
         " EDF re-weighting passes; automatic terms kept at z >= " + text::number(o.fit.selection_z, 4) +
         "; taus' correlation " + (o.fit.tau_correlation == analysis::TauCorrelation::modelled ? "modelled" : "ignored") + "\n";
  if (!p.command.empty()) out += "- Command: `" + p.command + "`\n";
  for (const auto& note : r.notes) out += "- Note: " + note + "\n";
  return out + "\n";
}

std::string criteria_text(const ValidationResult& r) {
  const auto& c = r.options.resolvability;
  return "A method **resolves** a coefficient when it gives an estimate in at least " +
         percent(1.0 - c.max_failure_fraction) + " of the trials and its RMSE is at most " +
         percent(c.max_relative_rmse) +
         " of the true value. Values marked *unresolved* are the Monte Carlo mean of estimates that do not meet "
         "this: the record does not determine that coefficient for that method, and a single estimate of it "
         "should not be quoted.\n\n"
         "Bias = mean - truth; RMSE = sqrt(mean((estimate - truth)^2)); relative values are against the truth. "
         "MC s.e. is the Monte Carlo standard error (bias: SD / sqrt(n); RMSE: delta method on the MSE's "
         "standard error, Morris, White & Crowther 2019). Coverage counts the trials whose interval contains "
         "the truth, over the trials that produced an interval; the range after it is the Clopper-Pearson 95 % "
         "interval of the true coverage. Failures count trials where the fit threw or left the term out.\n\n"
         "The comparison ranks only methods that fail in at most " + percent(c.max_failure_fraction) +
         " of the trials. Targets (docs/validation.md): ceres has the lowest RMSE, or within 5 % of it, on every coefficient "
         "some method resolves, and its 95 % intervals cover the truth in 93-97 % of 400 trials.\n";
}

// ---- reading ---------------------------------------------------------------------

[[noreturn]] void bad_key(const std::filesystem::path& path, const std::string& key, const std::string& rule) {
  throw InputError(rule, {.source = path.string(), .key = key});
}

const ordered_json& required(const ordered_json& object, const std::string& key, const std::filesystem::path& path) {
  if (!object.is_object() || !object.contains(key)) bad_key(path, key, "missing key");
  return object.at(key);
}

template <typename T>
T required_as(const ordered_json& object, const std::string& key, const std::filesystem::path& path) {
  try {
    return required(object, key, path).get<T>();
  } catch (const nlohmann::json::exception& e) {
    bad_key(path, key, std::string("wrong type: ") + e.what());
  }
}

std::optional<double> optional_as(const ordered_json& object, const std::string& key,
                                  const std::filesystem::path& path) {
  const ordered_json& v = required(object, key, path);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number()) bad_key(path, key, "must be a number or null");
  return v.get<double>();
}

RecordedCoefficient read_coefficient(const ordered_json& c, const std::string& method,
                                     const std::filesystem::path& path) {
  RecordedCoefficient rc;
  rc.method = method;
  try {
    rc.term = parse_noise_term(required_as<std::string>(c, "term", path));
  } catch (const InputError& e) {
    bad_key(path, "term", e.rule());
  }
  rc.truth = required_as<double>(c, "truth", path);
  rc.trials = required_as<long>(c, "trials", path);
  rc.estimates = required_as<long>(c, "estimates", path);
  rc.intervals = required_as<long>(c, "intervals", path);
  rc.covered = required_as<long>(c, "covered", path);
  rc.rmse = optional_as(c, "rmse", path);
  rc.rmse_standard_error = optional_as(c, "rmse_standard_error", path);
  rc.coverage = optional_as(c, "coverage", path);
  return rc;
}

RecordedTrial read_trial(const ordered_json& t, const std::filesystem::path& path) {
  RecordedTrial trial;
  trial.index = required_as<long>(t, "trial", path);
  trial.seed = required_as<std::uint64_t>(t, "seed", path);
  const ordered_json& methods = required(t, "methods", path);
  if (!methods.is_object()) bad_key(path, "trials[].methods", "must be an object");
  for (const auto& [name, m] : methods.items()) {
    std::array<RecordedEstimate, 5> estimates{};
    const bool ok = required_as<bool>(m, "ok", path);
    const ordered_json& given = required(m, "estimates", path);
    for (NoiseTerm term : kAllTerms) {
      const std::string key(symbol(term));
      if (!ok || !given.contains(key)) continue;
      RecordedEstimate& e = estimates[static_cast<std::size_t>(term)];
      e.estimated = true;
      e.value = required_as<double>(given.at(key), "value", path);
      if (given.at(key).contains("interval")) {
        const auto bounds = required_as<std::array<double, 2>>(given.at(key), "interval", path);
        e.has_interval = true;
        e.ci_low = bounds[0];
        e.ci_high = bounds[1];
      }
    }
    trial.methods.emplace_back(name, estimates);
  }
  return trial;
}

}  // namespace

std::string validation_results_json(const ValidationResult& r, const ValidationProvenance& provenance) {
  ordered_json methods = ordered_json::array();
  for (const auto& m : r.methods) methods.push_back(method_json(m));
  ordered_json notes = ordered_json::array();
  for (const auto& n : r.notes) notes.push_back(n);
  ordered_json doc = {
      {"format", kFormat},
      {"format_version", kFormatVersion},
      {"scenario",
       {{"name", r.scenario_name},
        {"file", provenance.scenario_file.empty() ? ordered_json(nullptr) : ordered_json(provenance.scenario_file)},
        {"description", r.scenario_description},
        {"generator_version", r.generator_version},
        {"flicker_method", r.flicker_method},
        {"axis", r.axis_name},
        {"sample_rate_hz", r.sample_rate_hz},
        {"duration_s", r.duration_s},
        {"samples_per_trial", r.samples_per_trial}}},
      {"options", options_json(r.options)},
      {"truth", truth_json(r)},
      {"taus_s", r.taus_s},
      {"notes", notes},
      {"methods", methods},
      {"comparison", ranking_json(r)},
      {"trials", trials_json(r)}};
  return doc.dump(2) + "\n";
}

std::string validation_summary_markdown(const ValidationResult& r) {
  std::string out;
  out += "Mean estimates (layout of the seed's Table 3, truth first):\n\n";
  out += overview_table(r, "Method", quoted_mean);
  out += "Relative RMSE:\n\n" + overview_table(r, "Method", cell_relative_rmse);
  out += confidence_label(r) + " interval coverage:\n\n" + overview_table(r, "Method", cell_coverage);
  out += "Per method:\n\n";
  for (const auto& m : r.methods) out += method_table(r, m);
  if (r.find(analysis::FitMethod::ceres) != nullptr) out += "Targets:\n\n" + targets_table(r);
  return out;
}

std::string validation_report_markdown(const ValidationResult& r, const ValidationProvenance& provenance) {
  std::string out = "# Validation of the noise-coefficient estimators: " + r.scenario_name + "\n\n";
  out += study_description(r, provenance);
  out += "## Mean estimates\n\nLayout of the seed paper's Table 3: the truth in the first row, then the mean of "
         "each method's estimates over the trials.\n\n";
  out += overview_table(r, "Method", quoted_mean);
  out += "## Relative RMSE\n\n" + overview_table(r, "Method", cell_relative_rmse);
  out += "## " + confidence_label(r) + " interval coverage\n\n" + overview_table(r, "Method", cell_coverage);
  out += "## Per method\n\n";
  for (const auto& m : r.methods) out += method_table(r, m);
  if (r.find(analysis::FitMethod::ceres) != nullptr) out += "## Targets\n\n" + targets_table(r);
  out += "## Definitions\n\n" + criteria_text(r);
  return out;
}

void write_validation_outputs(const std::filesystem::path& directory, const ValidationResult& result,
                              const ValidationProvenance& provenance) {
  check_validation_outputs(directory);
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw InputError("cannot create the output directory: " + ec.message(), {.source = directory.string()});
  write_file_atomically(directory / "results.json", validation_results_json(result, provenance));
  write_file_atomically(directory / "report.md", validation_report_markdown(result, provenance));
}

void check_validation_outputs(const std::filesystem::path& directory) {
  check_output_directory(directory);
  check_output_target(directory / "results.json");
  check_output_target(directory / "report.md");
  check_distinct_run_files({{"results.json", (directory / "results.json").string()},
                            {"report.md", (directory / "report.md").string()}});
}

const RecordedCoefficient* RecordedValidation::find(std::string_view method, NoiseTerm term) const {
  for (const auto& c : coefficients)
    if (c.method == method && c.term == term) return &c;
  return nullptr;
}

const std::array<RecordedEstimate, 5>* RecordedTrial::find(std::string_view method) const {
  for (const auto& [name, estimates] : methods)
    if (name == method) return &estimates;
  return nullptr;
}

RecordedValidation read_validation_results(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open the file", {.source = path.string()});
  ordered_json doc;
  try {
    doc = ordered_json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(std::string("not valid JSON: ") + e.what(), {.source = path.string()});
  }
  if (!doc.is_object() || doc.value("format", std::string()) != kFormat)
    bad_key(path, "format", std::string("not a ") + kFormat + " file");
  if (required_as<int>(doc, "format_version", path) != kFormatVersion)
    bad_key(path, "format_version", "unsupported version (expected " + std::to_string(kFormatVersion) + ")");
  RecordedValidation rv;
  const ordered_json& scenario = required(doc, "scenario", path);
  rv.scenario_name = required_as<std::string>(scenario, "name", path);
  rv.generator_version = required_as<std::string>(scenario, "generator_version", path);
  rv.duration_s = required_as<double>(scenario, "duration_s", path);
  const ordered_json& options = required(doc, "options", path);
  rv.trials = required_as<long>(options, "trials", path);
  rv.duration_override_s = optional_as(options, "duration_override_s", path);
  rv.seed = required_as<std::uint64_t>(options, "seed", path);
  rv.estimator = required_as<std::string>(options, "estimator", path);
  rv.terms = required_as<std::string>(options, "terms", path);
  rv.tau_grid = required_as<std::string>(options, "tau_grid", path);
  rv.confidence = required_as<double>(options, "confidence", path);
  rv.max_reweight_iterations = required_as<int>(options, "max_reweight_iterations", path);
  rv.selection_z = required_as<double>(options, "selection_z", path);
  rv.tau_correlation_modelled = required_as<std::string>(options, "tau_correlation", path) == "modelled";
  rv.ramp_model = required_as<std::string>(options, "ramp_model", path);
  rv.misfit_p_value = required_as<double>(options, "misfit_p_value", path);
  rv.methods = required_as<std::vector<std::string>>(options, "methods", path);
  for (const ordered_json& m : required(doc, "methods", path)) {
    const std::string method = required_as<std::string>(m, "method", path);
    for (const ordered_json& c : required(m, "coefficients", path))
      rv.coefficients.push_back(read_coefficient(c, method, path));
  }
  for (const ordered_json& t : required(doc, "trials", path)) rv.trial_records.push_back(read_trial(t, path));
  return rv;
}

}  // namespace gyronoise::io
