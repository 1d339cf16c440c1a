// gyronoise simulate: a gyro record with its exact truth, from a scenario file.
//
// Writes DIR/data.csv (or data.f64 / data_<axis>.f64) and DIR/truth.json by the
// protocol of io::write_run (io/output_run.hpp): everything that can fail on the input
// (the scenario, the options, a sample or truth value that cannot be represented) is
// checked and the whole record generated before the first file is written; the
// optional plot comes first, then data and truth become visible together, truth.json
// (with each data file's size and CRC-32) last.
//
// Before any work the memory and the disk are checked (simulator::choose_record_holding,
// io::check_run_disk_space). A record that does not fit in memory, but whose generators
// can run in blocks (RecordStream: anything but a too large exact flicker), is
// generated in blocks and each block written to the run's temporaries as it comes: the
// same bytes, the same protocol (the streamed io::write_run), a non-finite block still
// refused with nothing changed. Such a record cannot be plotted (the plot needs every
// sample): --plot is refused with it, exit 1, before the work. The environment variable
// GYRONOISE_SIMULATE_BLOCK_SAMPLES=N (for tests) forces the block path with N samples a
// block.
#include <algorithm>
#include <cstdlib>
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
#include "gyronoise/simulator/memory.hpp"
#include "gyronoise/simulator/record_stream.hpp"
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

/// How the record is held and written (chosen in the scenario reader's check, so that
/// a refusal names duration_s with its file and line).
struct RecordPlan {
  simulator::RecordHolding holding = simulator::RecordHolding::whole;
  std::size_t block_samples = 0;  ///< per axis, for RecordHolding::blocks
  bool forced = false;            ///< by GYRONOISE_SIMULATE_BLOCK_SAMPLES
};

/// GYRONOISE_SIMULATE_BLOCK_SAMPLES (tests only): a positive count forces blocks of it.
std::size_t forced_block_samples() {
  const char* text = std::getenv("GYRONOISE_SIMULATE_BLOCK_SAMPLES");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(text, &end, 10);
  if (*end != '\0' || n == 0 || n > (1ULL << 30))
    throw InputError("must be a sample count in [1, 2^30]", {.source = "environment", .key = "GYRONOISE_SIMULATE_BLOCK_SAMPLES", .value = text});
  return static_cast<std::size_t>(n);
}

/// Samples per axis in a block: about 2^18 samples in all, at least 4096 an axis.
std::size_t block_samples_for(const simulator::Scenario& s) {
  return std::max<std::size_t>(4096, std::min<std::size_t>(65536, (std::size_t{1} << 18) / s.axes.size()));
}

RecordPlan plan_record(const simulator::Scenario& s, const SimulateArgs& a, bool f64, std::size_t forced) {
  // The writer's buffer beside a whole record: f64 converts one axis at a time (8 bytes a sample).
  const simulator::MemoryPlan whole{.threads = a.threads, .after_bytes_per_sample = f64 ? sizeof(double) : 0};
  const std::size_t block = block_samples_for(s);
  // In blocks: each block twice (the generator's output and the writer's), the writer's text buffers.
  const simulator::MemoryPlan blocks{.threads = a.threads, .holds_record = false,
                                     .after_bytes = 2 * block * s.axes.size() * sizeof(double) + (std::size_t{4} << 20)};
  if (forced > 0) {
    simulator::check_memory(s, blocks);
    return {simulator::RecordHolding::blocks, forced, true};
  }
  const simulator::RecordHolding holding = simulator::choose_record_holding(s, whole, blocks, simulator::available_memory());
  return {holding, block};
}

void print_summary(const simulator::Scenario& scenario, const RecordPlan& plan, std::size_t axes,
                   std::size_t bursts) {
  std::cout << "gyronoise simulate: " << scenario.name << ", seed " << scenario.seed << ", " << axes
            << " axis(es) x " << scenario.sample_count() << " samples at " << scenario.sample_rate_hz << " Hz ("
            << scenario.duration_s << " s), " << bursts << " burst(s)\n";
  if (plan.holding == simulator::RecordHolding::blocks)
    std::cout << "generated and written in blocks of " << plan.block_samples
              << " samples (" << (plan.forced ? "GYRONOISE_SIMULATE_BLOCK_SAMPLES" : "the whole record does not fit in memory")
              << ")\n";
}

int run_simulate(const SimulateArgs& a) {
  const units::Unit& unit = rate_unit(a.units);
  const bool f64 = a.format == "f64";
  if (f64 && unit.symbol != "rad/s")
    throw UsageError("--units applies to csv only: f64 files have no header and are always rad/s");
  const auto format = f64 ? io::RecordWriteFormat::f64 : io::RecordWriteFormat::csv;

  const std::size_t forced = forced_block_samples();  // before the scenario: its error names no file
  RecordPlan plan;
  io::ScenarioOverrides overrides;
  overrides.seed = a.seed;
  overrides.duration_s = a.duration_s;
  overrides.check = [&](const simulator::Scenario& s) {
    plan = plan_record(s, a, f64, forced);
    if (plan.holding == simulator::RecordHolding::blocks && !a.plot.empty())
      throw InputError("the record (" + std::to_string(s.sample_count()) + " samples per axis) is generated in blocks " +
                           "to disk, and --plot needs it whole in memory: leave out --plot, or plot a shorter run",
                       {.key = "duration_s", .value = std::to_string(s.duration_s)});
    io::check_run_disk_space(a.out_dir.empty() ? "out/" + s.name : a.out_dir, s, format, unit);
  };
  const simulator::Scenario scenario = io::read_scenario_file(a.scenario_file, overrides);
  const std::string out_dir = a.out_dir.empty() ? "out/" + scenario.name : a.out_dir;
  io::check_output_directory(out_dir);  // before the work
  if (!a.plot.empty()) io::check_output_target(a.plot);
  simulator::SimulateOptions options;
  options.threads = a.threads;
  options.check_memory = false;  // checked above, for the holding chosen

  const std::vector<TimeSeries> layout = io::run_layout(scenario);
  std::optional<simulator::SimulationResult> whole;
  std::optional<simulator::RecordStream> stream;
  if (plan.holding == simulator::RecordHolding::whole) {
    whole = simulator::simulate(scenario, options);
    io::check_run_writable(whole->axes, format, unit, whole->truth);  // before any file is touched
  } else {
    stream.emplace(scenario, options);  // the blocks are checked as they are written
  }
  const simulator::Truth& truth = whole ? whole->truth : stream->truth();
  const std::filesystem::path dir = prepare_directory(out_dir);
  std::vector<std::pair<std::string, std::string>> run_files;
  for (const auto& p : io::run_file_paths(dir, layout, format, unit)) {
    io::check_output_target(p);  // e.g. a directory named truth.json: refused before any temporary
    io::check_distinct_outputs({{"--plot", a.plot}, {"--out", p.string()}});
    run_files.emplace_back("run file", p.string());
  }
  io::check_distinct_run_files(run_files);  // e.g. truth.json a symlink to data.csv
  if (!a.plot.empty()) {  // only with a whole record (plan_record)
    plots::SignalPlotOptions plot_options;
    if (!a.units.empty()) plot_options.unit = unit;
    plots::write_signal_plot(a.plot, whole->axes, truth, plot_options);
  }
  const io::RecordFiles record =
      whole ? io::write_run(dir, whole->axes, format, unit, truth)
            : io::write_run(dir, io::record_blocks(*stream, plan.block_samples), format, unit, truth);

  print_summary(scenario, plan, layout.size(), truth.bursts.size());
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
      sub.footer(
          "Memory and disk are checked before any work (exit 1 naming duration_s, the samples, the bytes needed "
          "and available). A record too large for memory is generated in blocks and written to disk as it is "
          "generated (the same bytes), unless its exact flicker needs the whole record (then `flicker: "
          "streaming` in the scenario allows it).\n");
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
                     "Output directory, created if needed (default: out/<scenario name>)")
          ->check(non_empty());
      sub.add_option("--format", args->format, "Data file format: csv (default) or f64")
          ->check(CLI::IsMember({"csv", "f64"}));
      sub.add_option("--units", args->units,
                     "Rate unit of the CSV columns, e.g. rad/s (default), deg/s, deg/h; the "
                     "column names end in it (rate_x_deg_s)")
          ->check(parsed_by([](const std::string& t) { units::find_unit(t, units::Dimension::rate); }, "UNIT"));
      sub.add_option("--plot", args->plot,
                     "Also draw the signal with its bursts shaded to this FILE.png or FILE.svg (in "
                     "deg/s, or in --units when given); refused (exit 1) for a record generated in "
                     "blocks")
          ->check(picture_name());
      sub.add_option("--threads,-j", args->threads,
                     "Worker threads (default 1); the output is identical for any value")
          ->check(integer_in(1, 256));
      return [args] { return run_simulate(*args); };
    }}};

}  // namespace
}  // namespace gyronoise::cli
