#pragma once
// Writers of a dynamic Allan variance run (analysis/davar.hpp, davar_adaptive.hpp,
// davar_tracks.hpp): the surface in long form, the window and index trace, the
// coefficient tracks, as CSV, as one JSON document, and a compact summary table.
//
// Time: each analysis time t_s is the time of its analysis sample counted from the
// record's first sample, t_s = time_offset_s + centre * tau0 (time_offset_s is where the
// analysed stretch starts, --start), so that the times line up with a truth's segments.
//
// surface.csv, one row per (window, tau), windows in time order, taus ascending:
//   t_s,window_samples,tau_s,m,n,deviation [U],ci_low [U],ci_high [U],edf,alpha
// with U the deviation unit (e.g. deg/h); n is the number of terms averaged.
// windows.csv, one row per analysis time:
//   t_s,window_samples,index,window_centre_s
// index is the fluctuation index named in the JSON and the table (the PID's input for an
// adaptive window; the same index of the fixed window otherwise); window_centre_s differs
// from t_s only for windows moved inwards at the ends (placement "shifted").
// tracks.csv, one row per analysis time:
//   t_s,window_s, then per coefficient C of the tracks, in the conventional unit V of C
//   (core/coefficients.hpp): C [V],C_ci_low [V],C_ci_high [V],C_resolved, then
//   fit_ok,chi2_per_dof.
// C_resolved is 1 or 0; an unresolved coefficient's interval is its one-sided bound
// [0, ci_high] (fit.hpp). Cells of a coefficient outside a window's model, and every
// coefficient cell of a window whose fit failed (fit_ok 0), are empty: never "nan".
//
// davar.json (nlohmann-json), column arrays of equal length rather than one object
// per point (a step-1 surface has 10^5..10^6 points):
//   { "source", "data_column", "samples", "sample_interval_s", "time_offset_s",
//     "estimator", "deviation_unit", "confidence", "window": { "rule", "placement",
//     "step_samples" }, "index": "noise-ratio",
//     "windows": { "t_s": [...], "window_samples": [...], "index": [...],
//                  "window_centre_s": [...] },
//     "surface": { "t_s", "window_samples", "tau_s", "m", "n", "deviation", "ci_low",
//                  "ci_high", "edf", "alpha" (arrays) },
//     "tracks": { "confidence", "terms": { "N": { "unit": "deg/sqrt(h)", "value": [...],
//                 "ci_low": [...], "ci_high": [...], "resolved": [...] }, ... },
//                 "fit_ok": [...], "chi2_per_dof": [...] } }     ("tracks" only if fitted)
// A cell that the CSV leaves empty is null in JSON.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/analysis/davar.hpp"
#include "gyronoise/analysis/davar_tracks.hpp"
#include "gyronoise/core/time_series.hpp"
#include "gyronoise/io/bag_stamps.hpp"

namespace gyronoise::io {

/// Everything the outputs state about one `gyronoise davar` run.
struct DavarReport {
  std::string source;               ///< record file name, "-" for standard input
  std::string data_column;          ///< column analysed
  SampleKind input_kind = SampleKind::rate;
  std::string input_unit;           ///< unit of the record's samples
  long samples = 0;                 ///< samples analysed (after --start / --end)
  double sample_interval_s = 1.0;   ///< tau0, s
  double time_offset_s = 0.0;       ///< time of the first analysed sample, s from the record's start
  std::string window_rule;          ///< how the windows were chosen, e.g. "fixed, 1001 samples"
  analysis::WindowPlacement placement = analysis::WindowPlacement::inside;
  long step_samples = 1;            ///< samples between analysis times
  double confidence = 0.683;        ///< two-sided probability of the surface's intervals
  analysis::DavarSurface surface;   ///< deviations, ci_low, ci_high in deviation_unit
  std::string deviation_unit;       ///< e.g. "deg/h"
  std::string index_name;           ///< "paper", "kurtosis", "noise-ratio"
  std::vector<double> index;        ///< one per window of the surface
  std::optional<analysis::CoefficientTracks> tracks;  ///< one point per window when present

  /// t_s of window k (see the file comment).
  double time_s(std::size_t k) const;
  /// Throws std::logic_error (GYRONOISE_EXPECTS) unless the parts agree in size and
  /// every number to be written is finite: the engine never returns otherwise.
  void check() const;
};

enum class DavarOutputFormat { table, csv, json };
std::string_view name(DavarOutputFormat format);               ///< "table", "csv", "json"
DavarOutputFormat parse_davar_output_format(std::string_view text);  ///< throws InputError

std::string davar_surface_csv(const DavarReport& report);
std::string davar_windows_csv(const DavarReport& report);
/// Precondition: report.tracks.
std::string davar_tracks_csv(const DavarReport& report);
std::string davar_json(const DavarReport& report);
/// A summary for a terminal: the run, the windows and taus and their time range, the
/// median deviation per tau over the windows, and per coefficient the median of its
/// resolved windows and how many windows resolved it.
std::string davar_table(const DavarReport& report);
/// table: davar_table; csv: davar_surface_csv; json: davar_json.
std::string format_davar(const DavarReport& report, DavarOutputFormat format);

// ---- Bags (docs/bags.md "Outputs"): one report per axis of one topic.
struct AxisDavarReport {
  std::string axis;     ///< "gx" ... "az"
  DavarReport report;
};
struct BagDavarReport {
  std::string source;   ///< the bag's path
  std::string format;   ///< "ros1", "ros2-sqlite3", "mcap"
  std::string topic;
  StampReport stamps;
  std::vector<AxisDavarReport> axes;
};
/// table: a preamble (bag, topic, stamps), then each axis's davar_table under
/// "# ==== axis gx"; csv: the surface CSV with a first column `axis`; json:
/// { "source", "format", "topic", "stamps", "axes": [ { "axis", "topic", <davar.json> } ] }.
std::string format_davar_bag(const BagDavarReport& bag, DavarOutputFormat format);

/// The files of `--out DIR`, in the order they are written: surface.csv, windows.csv,
/// tracks.csv (only with tracks) and davar.json.
std::vector<std::filesystem::path> davar_file_paths(const std::filesystem::path& directory, bool with_tracks);

/// Writes the files above into `directory` (which must exist): each to its temporary
/// (io::AtomicFile), all complete before the first is renamed into place, so a failure
/// leaves the directory as it was and no half-written file.
void write_davar_directory(const std::filesystem::path& directory, const DavarReport& report);

}  // namespace gyronoise::io
