// gyronoise simulate: a gyro record with its exact truth, from a scenario file.
//
// Writes DIR/data.csv (or data.f64 / data_<axis>.f64) and DIR/truth.json by the
// protocol of io::write_run (io/output_run.hpp): everything that can fail on the input
// (the scenario, the options, a sample or truth value that cannot be represented) is
// checked and the whole record generated before the first file is written; the
// optional plot comes first, then data and truth become visible together, truth.json
// (with each data file's size and CRC-32) last.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include "command.hpp"
#include "seed_option.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/output_run.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/io/record_writer.hpp"
#include "gyronoise/io/scenario_yaml.hpp"
#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/plots/signal_plot.hpp"
#include "gyronoise/simulator/simulate.hpp"
#include "option_checks.hpp"

namespace gyronoise::cli {
namespace {

struct SimulateArgs {
  std::string scenario_file;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration_s;
  std::string out_dir;  // default: out/<scenario name>
  std::string format = "csv";
  std::string units;    // default rad/s
  std::string plot;
  int threads = 1;
};

/// The --units value as a rate unit (checked when parsed: an unknown name is usage, exit 2).
const units::Unit& rate_unit(const std::string& symbol) {
  return units::find_unit(symbol.empty() ? "rad/s" : symbol, units::Dimension::rate);
}

std::filesystem::path prepare_directory(const std::string& dir) {
  io::check_output_directory(dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError("cannot create the output directory" + (ec ? ": " + ec.message() : ""),
                     {.source = dir});
  return dir;
}

int run_simulate(const SimulateArgs& a) {
  const units::Unit& unit = rate_unit(a.units);
  const bool f64 = a.format == "f64";
  if (f64 && unit.symbol != "rad/s")
    throw UsageError("--units applies to csv only: f64 files have no header and are always rad/s");

  io::ScenarioOverrides overrides;
  overrides.seed = a.seed;
  overrides.duration_s = a.duration_s;
  // The writer's buffer beside the record: f64 converts one axis at a time (8 bytes a sample).
  overrides.memory = simulator::MemoryPlan{.threads = a.threads, .after_bytes_per_sample = f64 ? sizeof(double) : 0};
  const simulator::Scenario scenario = io::read_scenario_file(a.scenario_file, overrides);
  const std::string out_dir = a.out_dir.empty() ? "out/" + scenario.name : a.out_dir;
  io::check_output_directory(out_dir);  // before the work
  if (!a.plot.empty()) io::check_output_target(a.plot);
  simulator::SimulateOptions options;
  options.threads = a.threads;
  const simulator::SimulationResult result = simulator::simulate(scenario, options);

  const auto format = f64 ? io::RecordWriteFormat::f64 : io::RecordWriteFormat::csv;
  io::check_run_writable(result.axes, format, unit, result.truth);  // before any file is touched
  const std::filesystem::path dir = prepare_directory(out_dir);
  for (const auto& p : io::run_file_paths(dir, result.axes, format, unit)) {
    io::check_output_target(p);  // e.g. a directory named truth.json: refused before any temporary
    io::check_distinct_outputs({{"--plot", a.plot}, {"--out", p.string()}});
  }
  if (!a.plot.empty()) {
    plots::SignalPlotOptions plot_options;
    if (!a.units.empty()) plot_options.unit = unit;
    plots::write_signal_plot(a.plot, result.axes, result.truth, plot_options);
  }
  const io::RecordFiles record = io::write_run(dir, result.axes, format, unit, result.truth);

  const std::size_t samples = result.axes.empty() ? 0 : result.axes.front().values.size();
  std::cout << "gyronoise simulate: " << scenario.name << ", seed " << scenario.seed << ", "
            << result.axes.size() << " axis(es) x " << samples << " samples at "
            << scenario.sample_rate_hz << " Hz (" << scenario.duration_s << " s), "
            << result.truth.bursts.size() << " burst(s)\n";
  std::vector<std::string> data_files;  // a CSV holds every axis: name it once
  for (const auto& f : record.files)
    if (std::find(data_files.begin(), data_files.end(), f.path) == data_files.end())
      data_files.push_back(f.path);
  for (const auto& f : data_files) std::cout << "wrote " << (dir / f).string() << "\n";
  std::cout << "wrote " << (dir / "truth.json").string() << "\n";
  if (!a.plot.empty()) std::cout << "wrote " << a.plot << "\n";
  return 0;
}

const Registrar kRegistrar{CommandSpec{
    "simulate",
    "Simulate a gyro record with known truth from a scenario file (data + truth.json)",
    10,
    [](CLI::App& sub) -> std::function<int()> {
      auto args = std::make_shared<SimulateArgs>();
      sub.add_option("scenario", args->scenario_file,
                     "Scenario file (YAML; schema in scenarios/README.md)")
          ->required()
          ->check(non_empty(Default::none));
      sub.add_option("--seed", args->seed, "Seed of the random streams (default: the scenario's)")
          ->check(seed_rule());
      sub.add_option("--duration", args->duration_s,
                     "Record length in s (default: the scenario's)")
          ->check(real_in(0.0, std::numeric_limits<double>::infinity(), End::open));
      sub.add_option("--out,-o", args->out_dir,
                     "Output directory, created if needed (default: out/<scenario name>)");
      sub.add_option("--format", args->format, "Data file format: csv (default) or f64")
          ->check(CLI::IsMember({"csv", "f64"}));
      sub.add_option("--units", args->units,
                     "Rate unit of the CSV columns, e.g. rad/s (default), deg/s, deg/h; the "
                     "column names end in it (rate_x_deg_s)")
          ->check(parsed_by([](const std::string& t) { units::find_unit(t, units::Dimension::rate); }, "UNIT"));
      sub.add_option("--plot", args->plot,
                     "Also draw the signal with its bursts shaded to this FILE.png or FILE.svg (in "
                     "deg/s, or in --units when given)")
          ->check(picture_name());
      sub.add_option("--threads,-j", args->threads,
                     "Worker threads (default 1); the output is identical for any value")
          ->check(integer_in(1, 256));
      return [args] { return run_simulate(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
