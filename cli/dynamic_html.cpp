#include "dynamic_html.hpp"

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_target.hpp"
#include "gyronoise/plots/davar_plot.hpp"
#include "gyronoise/plots/dynamic_plot.hpp"
#include "dynamic_surface.hpp"

namespace gyronoise::cli {
namespace {

std::string base64(const std::string& bytes) {
  static constexpr char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int s : {18, 12, 6, 0}) out += kTable[(v >> s) & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += kTable[(v >> 18) & 63];
    out += kTable[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kTable[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string html_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// A private scratch directory for the pictures, removed when it goes out of scope.
class Scratch {
 public:
  Scratch() {
    static long counter = 0;
    dir_ = std::filesystem::temp_directory_path() /
           ("gyronoise-dynamic-html-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::filesystem::path file(const std::string& name) const { return dir_ / name; }

 private:
  std::filesystem::path dir_;
};

std::vector<double> reference_times(const validation::DynamicStudyResult& r) {
  std::vector<double> t;
  for (const auto& e : r.reference) t.push_back(e.time_s);
  return t;
}

/// Trial 0's DAVAR traces (the overlapping ADEV at tau0, deg/h) with their detected edges.
std::vector<plots::TimeCurve> trace_curves(const validation::DynamicStudyResult& r) {
  const double to_deg_h = 1.0 / plots::default_deviation_unit().to_si;
  std::vector<plots::TimeCurve> curves;
  for (const auto& f : r.first_traces) {
    plots::TimeCurve c{.title = f.method, .time_s = f.trace.time_s, .value = {}, .edges_s = {}};
    for (double v : f.trace.value) c.value.push_back(v * to_deg_h);
    for (const auto& e : f.edges) c.edges_s.push_back(e.time_s);
    curves.push_back(std::move(c));
  }
  return curves;
}

/// Trial 0's N tracks (deg/sqrt(h)), windows with a positive estimate.
std::vector<plots::TimeCurve> n_tracks(const validation::DynamicStudyResult& r) {
  std::vector<plots::TimeCurve> curves;
  for (const auto& f : r.first_traces) {
    plots::TimeCurve c{.title = f.method + " N", .time_s = {}, .value = {}, .edges_s = {}};
    for (const auto& w : f.windows) {
      const validation::TermSample& n = w.terms[static_cast<std::size_t>(NoiseTerm::N)];
      if (!n.estimated || !(n.value > 0.0)) continue;
      c.time_s.push_back(w.time_s);
      c.value.push_back(to_conventional(NoiseTerm::N, n.value));
    }
    if (!c.time_s.empty()) curves.push_back(std::move(c));
  }
  return curves;
}

plots::TimeCurve n_truth(const validation::DynamicStudyResult& r) {
  plots::TimeCurve c{.title = "truth N", .time_s = {}, .value = {}, .edges_s = {}};
  for (const auto& s : r.truth.segments) {
    c.time_s.push_back(s.start_s);
    c.value.push_back(to_conventional(NoiseTerm::N, s.coefficients.N));
  }
  if (!r.truth.segments.empty()) {
    c.time_s.push_back(r.truth.segments.back().end_s);
    c.value.push_back(c.value.back());
  }
  return c;
}

std::vector<plots::ErrorSample> edge_errors(const validation::DynamicStudyResult& r) {
  std::vector<plots::ErrorSample> samples;
  for (std::size_t j = 0; j < r.options.methods.size(); ++j) {
    plots::ErrorSample s{.title = r.options.methods[j].name(), .errors_s = {}};
    for (const auto& t : r.trials)
      for (const auto& m : t.methods[j].score.matching.matches) s.errors_s.push_back(m.error_s);
    samples.push_back(std::move(s));
  }
  return samples;
}

std::string figure(const std::filesystem::path& png, const std::string& caption) {
  return "<figure><img alt=\"" + html_escaped(caption) + "\" src=\"data:image/png;base64," + base64(slurp(png)) +
         "\"><figcaption>" + html_escaped(caption) + "</figcaption></figure>\n";
}

/// Trial 0's DAVAR surface (heat map) and, for davar:adaptive, its window trace, the truth's
/// bursts shaded (dynamic_surface.hpp).
std::string surface_figures(const Scratch& scratch, const simulator::Scenario& scenario,
                            const validation::DynamicStudyResult& r) {
  const std::optional<FirstSurface> first = first_trial_surface(scenario, r);
  if (!first) return {};
  plots::DavarPicture p;
  p.surface = &first->surface;
  p.deviation_unit = std::string(first->surface.rate_unit->symbol);
  p.times_s = first->times_s;
  p.index = first->index;
  p.index_name = first->index_name;
  p.truth = &first->truth;
  p.truth_axis = r.axis_name;
  p.title = "Trial 0, " + first->method + ", axis " + r.axis_name;
  plots::DavarPlotOptions options;
  options.gnuplot.width_px = 1200;
  options.gnuplot.height_px = 500;
  std::string out;
  plots::plot_davar_heatmap(scratch.file("surface.png"), p, options);
  out += figure(scratch.file("surface.png"), "Trial 0: the DAVAR surface of " + first->method +
                                                 " (overlapping deviation over time and tau, deg/h), the bursts of "
                                                 "the truth shaded");
  if (!first->adaptive) return out;  // a fixed window's length does not move
  plots::plot_davar_window(scratch.file("window.png"), p, options);
  out += figure(scratch.file("window.png"), "Trial 0: the adaptive window trace of " + first->method +
                                                " (window length in samples and fluctuation index " +
                                                first->index_name + " against time), the bursts of the truth shaded");
  return out;
}

std::string figures(const simulator::Scenario& scenario, const validation::DynamicStudyResult& r) {
  const Scratch scratch;
  plots::GnuplotOptions wide;
  wide.width_px = 1200;
  wide.height_px = 500;
  std::string out = surface_figures(scratch, scenario, r);
  const std::vector<double> edges = reference_times(r);
  const auto traces = trace_curves(r);
  if (!traces.empty()) {
    plots::plot_time_curves(scratch.file("trace.png"), traces, edges, "ADEV at tau0 [deg/h]", nullptr, wide);
    out += figure(scratch.file("trace.png"),
                  "Trial 0: the window trace (overlapping ADEV at tau0 of each window) of every DAVAR method, its "
                  "detected edges (marks) and the reference edges (dashed)");
  }
  const auto tracks = n_tracks(r);
  if (!tracks.empty()) {
    const plots::TimeCurve truth = n_truth(r);
    plots::plot_time_curves(scratch.file("tracks.png"), tracks, edges, "N [deg/sqrt(h)]", &truth, wide);
    out += figure(scratch.file("tracks.png"), "Trial 0: the N tracks of every DAVAR method with the truth (black)");
  }
  if (!r.trials.empty()) {
    plots::plot_error_histograms(scratch.file("errors.png"), edge_errors(r), 0.05);
    out += figure(scratch.file("errors.png"),
                  "Edge errors (detected - reference) of the matched edges of every trial, per method, 0.05 s bins");
  }
  return out;
}

}  // namespace

void check_dynamic_html(const std::filesystem::path& directory) { io::check_output_target(directory / "report.html"); }

void write_dynamic_html(const std::filesystem::path& directory, const simulator::Scenario& scenario,
                        const validation::DynamicStudyResult& result, const std::string& report_markdown) {
  std::string html = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Dynamic validation: " +
                     html_escaped(result.scenario_name) +
                     "</title>\n<style>body{font-family:sans-serif;max-width:1300px;margin:auto}"
                     "pre{font-size:12px;overflow-x:auto}img{max-width:100%}</style></head><body>\n";
  html += "<h1>Dynamic validation: " + html_escaped(result.scenario_name) + "</h1>\n";
  html += figures(scenario, result);
  html += "<h2>The report (report.md)</h2>\n<pre>" + html_escaped(report_markdown) + "</pre>\n</body></html>\n";
  io::write_file_atomically(directory / "report.html", html);
}

}  // namespace gyronoise::cli
