#pragma once
// Reader of ready Allan curves (tau and deviation columns) for `gyronoise fit`.
//
// Format: delimited text with a header line naming the columns (case-insensitive, any
// order), by the record reader's rules (one delimited-text layer, io/src/delimited_text.hpp):
// cells separated by ';' when the header holds one, else ',', else blanks or tabs; a
// cell wholly in double quotes read without them; blank lines and lines whose first
// non-blank character is '#' skipped; '\r\n' and old-Mac '\r' line ends and a UTF-8
// byte-order mark accepted; UTF-16, compressed or binary data refused, named. Standard
// input or a device is read to at most half the memory available. The CSV that
// `gyronoise allan --output csv` writes is such a file.
//   tau_s      (required; alias "tau") averaging time, s, > 0, strictly increasing
//   deviation  (required; aliases "adev", "oadev", "dev", "sigma") the Allan-family
//              deviation of a RATE record, > 0, in the unit stated (see below)
//   n          (optional) number of terms averaged at that tau (Stable32's "#")
//   edf        (optional) equivalent degrees of freedom, > 0
//   m          (optional) averaging factor, tau = m * tau0
//   alpha      (optional) power-law noise type used for the EDF, -4..2
//   estimator  (optional) adev, oadev, ...; one file may hold several (pick one with
//              CurveReadOptions::estimator)
//   unit       (optional) the deviation's unit, the same on every row
// Other columns (ci_low, ci_high, ...) are ignored.
//
// The unit must be stated: CurveReadOptions::unit, a "unit" column, or a unit at the
// end of the deviation header, written as a record's column names write it
// ("deviation [deg/h]", "oadev (deg/h)", "deviation_deg_h"; io::unit_from_column_name);
// several that disagree are an error. It must
// be a rate unit (rad/s, deg/s, deg/h, ...): TDEV (an angle) cannot be fitted.
//
// Record facts the fit needs for each point's EDF (and for the correlation of the taus):
// the sample interval tau0 (CurveReadOptions::tau0_s; else tau / m of the m column;
// else the smallest tau, i.e. the curve is assumed to start at m = 1), and the record
// length N in phase points: N = round(duration / tau0) + 1 from
// CurveReadOptions::duration_s, else inferred from the n column with the estimator's
// term count (oadev n = N - 2m, mdev/tdev N - 3m + 1, ohdev N - 3m, adev
// floor((N-1)/m) - 1, hdev floor((N-1)/m) - 2, totdev N - 2; NIST SP 1065 s.5), which
// must agree on every row within the rounding of the non-overlapped counts. Without
// n, edf or a duration the curve cannot be weighted: InputError. With edf but no
// record length, the EDFs are used as given and the taus are treated as independent.
//
// Everything is returned in SI (deviation in rad/s). Every rule broken throws
// InputError naming the source, the line, the column and the value.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "gyronoise/analysis/fit.hpp"

namespace gyronoise::io {

struct CurveReadOptions {
  std::string unit;                   ///< deviation unit; "" = from the file
  std::string estimator;              ///< "" = the file's estimator column, else oadev
  std::optional<double> duration_s;   ///< record length T, s (> 0)
  std::optional<double> tau0_s;       ///< sample interval, s (> 0)
  /// Throws InputError naming the option if a value is out of range.
  void validate() const;
};

struct CurveFile {
  analysis::FitInput input;     ///< points in SI, with the record facts when known
  std::string source;           ///< file name, "-" for standard input
  std::string unit;             ///< the deviation unit as stated
  bool has_n = false;           ///< the file had an n column
  bool has_edf = false;         ///< the file had an edf column
};

/// Reads `path` ("-" = standard input).
CurveFile read_curve_file(const std::filesystem::path& path, const CurveReadOptions& options = {});
/// Parses curve text; `source` names it in errors.
CurveFile parse_curve_text(std::string_view text, const std::string& source,
                           const CurveReadOptions& options = {});

/// True when the text's first header line names a tau or a deviation column, i.e. it
/// is a curve file rather than a record (used by `gyronoise fit` to tell them apart); a
/// curve missing one of the two is then refused by parse_curve_text as "missing column".
bool looks_like_curve(std::string_view text);

}  // namespace gyronoise::io
