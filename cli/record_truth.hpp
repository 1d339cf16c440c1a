#pragma once
// A simulator's truth.json given beside a record (`--truth` of davar and changes): which
// of its axes the record is, and the check that it describes this record.
#include <string>

#include "gyronoise/io/truth_json.hpp"
#include "gyronoise/simulator/truth.hpp"
#include "record_options.hpp"

namespace gyronoise::cli {

/// The truth's axis the record is: by the data file's column recorded in truth.json, else
/// its only axis, else the axis named as the column. InputError naming `truth_path` and
/// the axes when none is.
std::string truth_axis(const io::TruthFile& file, const LoadedRecord& record, const std::string& truth_path);

/// Refuses (InputError naming `truth_path` and the key) a truth of another sample rate or
/// duration than the record's; with --start / --end (`stretch_cut`) the analysed stretch
/// must lie inside the truth's duration.
void check_truth_matches(const simulator::Truth& truth, const LoadedRecord& record, bool stretch_cut,
                         const std::string& truth_path);

}  // namespace gyronoise::cli
