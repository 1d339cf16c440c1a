// gyronoise tune-pid: tunes the PID-DAVAR window law's gains (and set-point) with NLopt
// against the simulator's truth on training scenarios (docs/pid-tuning.md), prints the
// block of analysis/src/pid_defaults.hpp and writes the result as JSON.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "gyronoise/analysis/davar_adaptive.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/validation/pid_tuning.hpp"
#include "gyronoise/validation/seeds.hpp"
#include "option_checks.hpp"
#include "seed_option.hpp"

namespace gyronoise::cli {
namespace {

// The defaults are the library's (TrainingSetOptions, PidTuningOptions), which the
// reproduction test (tests/regression/test_pid_tuning_reproduce.cpp) uses: the documented
// command and the test cannot drift apart.
const validation::TrainingSetOptions kSetDefaults{};
const validation::PidTuningOptions kTuningDefaults{};

struct TunePidArgs {
  std::string index = "all";
  std::vector<std::string> scenarios;
  std::vector<std::string> held_out;
  long trials = kSetDefaults.trials;
  long max_factor = kSetDefaults.max_factor;
  std::string fixed;  ///< fixed windows scored as baselines, s, comma-separated
  std::optional<std::uint64_t> seed;
  long max_evaluations = kTuningDefaults.max_evaluations;
  int threads = 1;
  bool gains_only = false;
  std::string out_file;
};

std::vector<analysis::FluctuationIndex> parse_indices(const std::string& text) {
  if (text == "all")
    return {analysis::FluctuationIndex::paper, analysis::FluctuationIndex::kurtosis,
            analysis::FluctuationIndex::noise_ratio};
  return {analysis::parse_fluctuation_index(text)};
}

std::vector<double> parse_fixed(const std::string& text) {
  std::vector<double> out;
  if (text.empty()) return out;
  for (const std::string& item : text::comma_list(text, {.source = "--fixed"}, "10,20,30")) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !std::isfinite(v) || v <= 0.0)
      throw InputError("a fixed window is a duration in s, finite and > 0", {.source = "--fixed", .value = item});
    out.push_back(v);
  }
  return out;
}

/// The objective of fixed windows (baselines) on the training and held-out records.
nlohmann::json fixed_json(const std::vector<double>& fixed, const std::vector<validation::TuningRecord>& records,
                          const std::vector<simulator::Scenario>& held,
                          const std::vector<std::vector<validation::TuningRecord>>& held_records, int threads) {
  nlohmann::json out = nlohmann::json::array();
  for (double seconds : fixed) {
    const validation::WindowLaw law = validation::fixed_window_law(seconds);
    nlohmann::json held_json = nlohmann::json::array();
    for (std::size_t i = 0; i < held.size(); ++i)
      held_json.push_back(
          {{"scenario", held[i].name}, {"objective", validation::tuning_objective(held_records[i], law, threads)}});
    out.push_back({{"window_s", seconds},
                   {"objective_training", validation::tuning_objective(records, law, threads)},
                   {"held_out", held_json}});
  }
  return out;
}

std::vector<simulator::Scenario> read_scenarios(const std::vector<std::string>& files) {
  std::vector<simulator::Scenario> out;
  for (const std::string& f : files) out.push_back(io::read_scenario_file(f));
  return out;
}

/// A held-out scenario must not be a training one: scored on its own noise it would
/// say nothing about scenarios the gains have not seen.
void check_held_out(const std::vector<simulator::Scenario>& training, const std::vector<simulator::Scenario>& held,
                    const std::vector<std::string>& held_files) {
  for (std::size_t i = 0; i < held.size(); ++i)
    for (const simulator::Scenario& t : training)
      if (t.name == held[i].name)
        throw InputError("a held-out scenario must not be a training scenario (same name)",
                         {.source = held_files[i], .key = "name", .value = held[i].name});
}

std::string command_line(const TunePidArgs& a, std::uint64_t seed) {
  std::ostringstream cmd;
  cmd << "gyronoise tune-pid --index " << a.index << " --scenarios";
  for (const std::string& s : a.scenarios) cmd << ' ' << s;
  if (!a.held_out.empty()) {
    cmd << " --held-out";
    for (const std::string& s : a.held_out) cmd << ' ' << s;
  }
  cmd << " --trials " << a.trials << " --seed " << seed << " --max-factor " << a.max_factor
      << " --max-evaluations " << a.max_evaluations;
  if (a.gains_only) cmd << " --gains-only";
  if (!a.fixed.empty()) cmd << " --fixed " << a.fixed;
  if (!a.out_file.empty()) cmd << " --out " << a.out_file;
  return cmd.str();
}

/// The objective of the law with one index's gains and set-point on `records`.
double objective_of(const std::vector<validation::TuningRecord>& records, analysis::FluctuationIndex index,
                    const analysis::PidGains& gains, double set_point, int threads) {
  analysis::AdaptiveWindowOptions o;
  o.index = index;
  o.gains = gains;
  o.set_point = set_point;
  return validation::tuning_objective(records, validation::pid_window_law(o), threads);
}

nlohmann::json values_json(const analysis::PidGains& g, double set_point) {
  return {{"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}, {"set_point", set_point}};
}

nlohmann::json result_json(const validation::PidTuningResult& r, const nlohmann::json& held_out) {
  nlohmann::json bounds = nlohmann::json::array();
  for (const validation::SearchParameter& p : r.parameters)
    bounds.push_back({{"name", p.name}, {"lower", p.lower}, {"upper", p.upper}, {"log_scale", p.log_scale}});
  return {{"index", std::string(analysis::name(r.index))},
          {"start", values_json(r.start_gains, r.start_set_point)},
          {"tuned", values_json(r.gains, r.set_point)},
          {"objective_start", r.objective_start},
          {"objective_tuned", r.objective_tuned},
          {"evaluations", r.evaluations},
          {"search", bounds},
          {"held_out", held_out}};
}

int run_tune_pid(const TunePidArgs& a) {
  if (!a.out_file.empty()) io::check_output_target(a.out_file);
  const std::vector<analysis::FluctuationIndex> indices = parse_indices(a.index);
  const std::vector<double> fixed = parse_fixed(a.fixed);
  const std::vector<simulator::Scenario> training = read_scenarios(a.scenarios);
  const std::vector<simulator::Scenario> held = read_scenarios(a.held_out);
  check_held_out(training, held, a.held_out);
  const std::uint64_t seed = a.seed.value_or(kSetDefaults.seed);
  const auto start = std::chrono::steady_clock::now();

  const validation::TrainingSetOptions set{
      .trials = a.trials, .seed = seed, .threads = a.threads, .max_factor = a.max_factor};
  const std::vector<validation::TuningRecord> records = validation::simulate_training_set(training, set);
  // Held-out records from their own seed stream, so that none repeats a training record.
  validation::TrainingSetOptions held_set = set;
  held_set.seed = validation::splitmix64_mix(seed);
  std::vector<std::vector<validation::TuningRecord>> held_records;
  for (const simulator::Scenario& s : held)
    held_records.push_back(validation::simulate_training_set(std::span(&s, 1), held_set));

  std::vector<validation::PidTuningResult> results;
  nlohmann::json results_json = nlohmann::json::array();
  for (analysis::FluctuationIndex index : indices) {
    validation::PidTuningOptions o;
    o.index = index;
    o.max_evaluations = a.max_evaluations;
    o.tune_set_point = !a.gains_only;
    o.threads = a.threads;
    const validation::PidTuningResult r = validation::tune_pid(records, o);
    nlohmann::json held_json = nlohmann::json::array();
    for (std::size_t i = 0; i < held.size(); ++i)
      held_json.push_back(
          {{"scenario", held[i].name},
           {"objective_start", objective_of(held_records[i], index, r.start_gains, r.start_set_point, a.threads)},
           {"objective_tuned", objective_of(held_records[i], index, r.gains, r.set_point, a.threads)}});
    results_json.push_back(result_json(r, held_json));
    results.push_back(r);
  }
  const nlohmann::json fixed_results = fixed_json(fixed, records, held, held_records, a.threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string command = command_line(a, seed);
  std::cout << "// Tuned by: " << command << "\n" << validation::pid_defaults_block(results);
  if (!a.out_file.empty()) {
    nlohmann::json doc = {{"command", command},
                          {"scenarios", a.scenarios},
                          {"held_out", a.held_out},
                          {"trials", a.trials},
                          {"seed", seed},
                          {"max_factor", a.max_factor},
                          {"max_evaluations", a.max_evaluations},
                          {"tune_set_point", !a.gains_only},
                          {"results", results_json},
                          {"fixed", fixed_results}};
    io::AtomicFile out(a.out_file);
    out.stream() << doc.dump(2) << "\n";
    out.commit();
  }
  for (const nlohmann::json& r : results_json) {
    std::cerr << "gyronoise tune-pid: " << r["index"].get<std::string>() << ": training objective "
              << text::number(r["objective_start"].get<double>(), 4) << " -> "
              << text::number(r["objective_tuned"].get<double>(), 4);
    for (const nlohmann::json& h : r["held_out"])
      std::cerr << "; held-out " << h["scenario"].get<std::string>() << " "
                << text::number(h["objective_start"].get<double>(), 4) << " -> "
                << text::number(h["objective_tuned"].get<double>(), 4);
    std::cerr << "\n";
  }
  for (const nlohmann::json& f : fixed_results) {
    std::cerr << "gyronoise tune-pid: fixed " << text::number(f["window_s"].get<double>()) << " s: training "
              << text::number(f["objective_training"].get<double>(), 4);
    for (const nlohmann::json& h : f["held_out"])
      std::cerr << "; held-out " << h["scenario"].get<std::string>() << " " << text::number(h["objective"].get<double>(), 4);
    std::cerr << "\n";
  }
  std::fprintf(stderr, "gyronoise tune-pid: %zu record(s), %zu index(es) in %s s on %d thread(s)\n", records.size(),
               indices.size(), text::fixed(seconds, 1).c_str(), a.threads);
  return 0;
}

const Registrar kRegistrar{CommandSpec{
    "tune-pid",
    "Tune the PID-DAVAR window law's gains with NLopt against simulated truth (docs/pid-tuning.md)",
    75,
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<TunePidArgs>();
      sub.add_option("--index", args->index,
                     "Fluctuation index to tune: paper, kurtosis, noise-ratio or all (default all)")
          ->check(parsed_by([](const std::string& t) { parse_indices(t); }, "INDEX"));
      sub.add_option("--scenarios", args->scenarios,
                     "Training scenario files (YAML; scenarios/training/*.yaml), never the scored ones")
          ->required()
          ->expected(1, -1)
          ->check(non_empty(Default::none));
      sub.add_option("--held-out", args->held_out,
                     "Scenario files scored with the start and the tuned gains, not trained on "
                     "(e.g. scenarios/pid_davar_paper_vibration.yaml)")
          ->expected(1, -1)
          ->check(non_empty(Default::none));
      sub.add_option("--trials,-n", args->trials, "Records simulated per scenario (default 3)")
          ->check(integer_in(1, 1000));
      sub.add_option("--max-factor", args->max_factor,
                     "The objective's largest tau in samples: octaves 1, 2, 4, ... up to it (default 256); "
                     "every window must hold 3 times it")
          ->check(integer_in(1, 4096));
      sub.add_option("--seed", args->seed, "Master seed of the records (default 20261222)")->check(seed_rule());
      sub.add_option("--max-evaluations", args->max_evaluations,
                     "Objective evaluations per index: half DIRECT-L, half BOBYQA (default 240)")
          ->check(integer_in(16, 100000));
      sub.add_option("--threads,-j", args->threads, "Worker threads (default 1); the result is identical for any value")
          ->check(integer_in(1, 256));
      sub.add_flag("--gains-only", args->gains_only,
                   "Search the gains only, the set-point kept at its start (default: gains and set-point)");
      sub.add_option("--fixed", args->fixed,
                     "Also score fixed windows of these durations in s (comma-separated, e.g. 10,20,30) as baselines")
          ->check(parsed_by([](const std::string& t) { parse_fixed(t); }, "LIST"));
      sub.add_option("--out,-o", args->out_file, "Write the result as JSON to FILE")->check(non_empty());
      return [args] { return run_tune_pid(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
