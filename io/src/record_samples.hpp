#pragma once
// The samples of a record, whatever its format: the vector they go into (checked
// against the memory first), the reader's minimum count, and the Record assembled from
// them. Private to the io library.
#include <cstddef>
#include <string>
#include <vector>

#include "gyronoise/core/units.hpp"
#include "gyronoise/io/record_reader.hpp"

namespace gyronoise::io::detail {

/// A sample vector with room for `capacity` values and no element yet; InputError
/// naming `source` when the memory is not there.
std::vector<double> sample_vector(std::size_t capacity, const std::string& source);

/// The reader's own minimum (a rate record gives N + 1 phase points, an angle record
/// N; the phase needs 3); each estimator's, larger, is checked before it runs.
void check_sample_count(std::size_t n, SampleKind kind, const std::string& source);

Record assemble(std::vector<double> values, double tau0, const units::Unit& unit,
                const RecordReadOptions& options, RecordInfo info);

}  // namespace gyronoise::io::detail
