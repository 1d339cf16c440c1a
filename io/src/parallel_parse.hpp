#pragma once
// Reading the rows of a delimited record into its samples, the rows after the first
// ones split over two threads when the text is large (RecordReadOptions::
// parser_threads). Parsing is exact: the samples and the errors are those of a
// sequential read. Private to the io library.
#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "record_rows.hpp"
#include "timestamps.hpp"

namespace gyronoise::io::detail {

/// Where parsed rows go: the samples, the time check, the line of the first row.
struct RowSink {
  std::vector<double>* values;
  TimeChecker* clock;  // null without a time column
  long first_line;
};

/// Reads up to max_rows rows (all when 0) from the cursor into the sink. A set `stop`
/// flag (another chunk failed) ends the work early.
void read_rows(LineCursor& cursor, const Layout& layout, const RowSpec& spec, const std::string& source,
               RowSink& sink, std::size_t max_rows, const std::atomic<bool>* stop);

/// The rows after the first ones. Large inputs are cut at a line end near the middle;
/// the second half is parsed by a second thread into its own vector with its own time
/// checker (same expected step), then appended. Errors are reported as a sequential
/// read would: the first half's first, then the step across the cut, then the second
/// half's.
void read_rest(LineCursor& cursor, const Layout& layout, const RowSpec& spec, const std::string& source,
               RowSink& sink, const RecordReadOptions& options);

}  // namespace gyronoise::io::detail
