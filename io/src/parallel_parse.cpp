// Reading a delimited record's rows, on one or two threads (parallel_parse.hpp).
#include "parallel_parse.hpp"

#include <cstring>
#include <exception>
#include <optional>
#include <system_error>
#include <thread>

#include "record_samples.hpp"

namespace gyronoise::io::detail {

void read_rows(LineCursor& cursor, const Layout& layout, const RowSpec& spec,
               const std::string& source, RowSink& sink, std::size_t max_rows,
               const std::atomic<bool>* stop) {
  Line line;
  for (std::size_t rows = 0; max_rows == 0 || rows < max_rows; ++rows) {
    if (stop && (rows & 0xFFFF) == 0 && stop->load(std::memory_order_relaxed)) return;
    double v = 0.0;
    double t = 0.0;
    long number = 0;
    if (fast_row(cursor, spec, v, t)) {
      number = cursor.line_number();
    } else if (cursor.next(line)) {
      general_row(line, layout, spec, source, v, t);
      number = line.number;
    } else {
      return;
    }
    if (sink.first_line == 0) sink.first_line = number;
    if (sink.clock) sink.clock->add(t * spec.time_scale, number);
    sink.values->push_back(v);
  }
}

void read_rest(LineCursor& cursor, const Layout& layout, const RowSpec& spec,
               const std::string& source, RowSink& sink, const RecordReadOptions& options) {
  const char* begin = cursor.position();
  const char* end = cursor.end();
  const auto bytes = static_cast<std::size_t>(end - begin);
  const bool split = options.parser_threads != 1 && bytes >= options.parallel_min_bytes &&
                     (!sink.clock || sink.clock->expected_known());
  const char* cut = split ? static_cast<const char*>(std::memchr(begin + bytes / 2, '\n', bytes - bytes / 2)) : nullptr;
  if (!cut || cut + 1 >= end) {
    read_rows(cursor, layout, spec, source, sink, 0, nullptr);
    return;
  }
  ++cut;  // the second half starts at the beginning of a line
  long lines_before_cut = cursor.line_number();
  for (const char* p = begin; (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(cut - p))));)
    ++lines_before_cut, ++p;

  LineCursor first_half(begin, cut, cursor.line_number());
  LineCursor second_half(cut, end, lines_before_cut);
  std::vector<double> second_values = sample_vector(second_half.remaining_lines() + 1, source);
  std::optional<TimeChecker> second_clock;
  if (sink.clock) second_clock.emplace(sink.clock->continuation());
  RowSink second{&second_values, second_clock ? &*second_clock : nullptr, 0};
  std::atomic<bool> stop{false};
  std::exception_ptr second_error;
  const auto read_second_half = [&] {
    try {
      read_rows(second_half, layout, spec, source, second, 0, &stop);
    } catch (...) {
      second_error = std::current_exception();
    }
  };
  std::optional<std::thread> worker;
  try {
    worker.emplace(read_second_half);
  } catch (const std::system_error&) {
    // No thread to be had (a process or memory limit): the same halves, one after the
    // other, give the same samples.
  }
  try {
    read_rows(first_half, layout, spec, source, sink, 0, nullptr);
  } catch (...) {
    stop = true;
    if (worker) worker->join();
    throw;
  }
  if (worker)
    worker->join();
  else
    read_second_half();
  cursor = second_half;
  if (second_error && second.values->empty()) std::rethrow_exception(second_error);
  if (sink.clock && second_clock) sink.clock->absorb(*second_clock);
  if (second_error) std::rethrow_exception(second_error);
  if (sink.first_line == 0) sink.first_line = second.first_line;
  sink.values->insert(sink.values->end(), second_values.begin(), second_values.end());
}

}  // namespace gyronoise::io::detail
