#pragma once
// truth.json: the ground truth of a simulated run, written beside its data. The keys,
// their units and an example are documented in docs/truth-format.md. Every physical
// number is stored in SI under a key that names its unit (N_rad_per_sqrt_s, start_s);
// the coefficients are repeated in conventional units (N_deg_per_sqrt_h, ...) for
// people. Doubles are written as the shortest text that reads back to the same value,
// so write -> read gives back a Truth equal in every bit.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/simulator/truth.hpp"

namespace gyronoise::io {

/// Name of the format and its version, written as "format" and "format_version".
inline constexpr std::string_view kTruthFormat = "gyronoise-truth";
inline constexpr int kTruthFormatVersion = 1;
/// "quantizer_model" of an axis with a real quantizer: how its expected_adev includes it
/// (the dithered form; each point's "quantizer_bound_rel" bounds that approximation).
inline constexpr std::string_view kQuantizerModel = "dithered";

/// The data files of the run (optional in truth.json, under "record"), so that a
/// reader of the truth can find the samples it describes.
struct RecordFiles {
  struct File {
    std::string axis;    ///< axis name
    std::string path;    ///< file name relative to truth.json's directory
    std::string column;  ///< CSV column name; empty for a one-column f64 file
    /// The file's size in bytes and the CRC-32 (ISO-HDLC, as zlib's crc32) of all its
    /// bytes, so that a reader can check that data and truth belong together
    /// (check_run_directory); absent in files written before they were recorded.
    std::optional<std::uint64_t> size_bytes;
    std::optional<std::uint32_t> crc32;
    bool operator==(const File&) const = default;
  };
  std::string format;    ///< "csv" or "f64"
  std::string unit;      ///< canonical unit symbol of the rate samples, e.g. "rad/s"
  std::vector<File> files;
  bool operator==(const RecordFiles&) const = default;
};

/// Everything truth.json holds.
struct TruthFile {
  simulator::Truth truth;
  std::optional<RecordFiles> record;
};

/// The JSON text (2-space indented, keys in a fixed order, ends with a newline).
/// Throws InputError naming the JSON path of the first number that is not finite
/// (JSON cannot hold it): a scenario whose values cannot be represented.
std::string truth_to_json(const simulator::Truth& truth, const RecordFiles* record = nullptr);

/// Parses truth.json text. Throws InputError naming `source`, the line (for syntax
/// errors) or the JSON path of the key (e.g. "/axes/0/segments/2/N_rad_per_sqrt_s") for
/// a missing key, a wrong type, an unknown format version, or conventional-unit
/// coefficients that disagree with the SI ones (a hand-edited file).
TruthFile truth_from_json(std::string_view json_text, const std::string& source);

/// Writes `path` atomically (io::AtomicFile).
void write_truth_json(const std::filesystem::path& path, const simulator::Truth& truth,
                      const RecordFiles* record = nullptr);

/// Reads a truth.json file; errors as truth_from_json.
TruthFile read_truth_json(const std::filesystem::path& path);

}  // namespace gyronoise::io
