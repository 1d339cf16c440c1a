// The delimited-text layer of the record and curve readers (delimited_text.hpp).
#include "delimited_text.hpp"

#include <charconv>
#include <cmath>
#include <system_error>
#include <utility>

#include "gyronoise/core/error.hpp"
#include "input_text.hpp"

namespace gyronoise::io::detail {

std::string_view trim_cell(std::string_view s) {
  while (!s.empty() && (is_blank(s.front()) || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string_view prepared_text(std::string_view content, const std::string& source, std::string& storage) {
  check_text_bytes(content, source);
  if (!has_cr_only_line_ends(content)) return content;
  check_memory_for(content.size(), "the text with its line ends converted", source);
  storage = with_lf_line_ends(content);
  return storage;
}

// ---------------------------------------------------------------- lines

LineCursor::LineCursor(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {
  if (text.size() >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;  // UTF-8 BOM
}

bool LineCursor::next(Line& line) {
  while (p_ < end_) {
    const char* nl = static_cast<const char*>(std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)));
    const char* stop = nl ? nl : end_;
    std::string_view text(p_, static_cast<std::size_t>(stop - p_));
    p_ = nl ? nl + 1 : end_;
    ++number_;
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    std::size_t first = 0;
    while (first < text.size() && is_blank(text[first])) ++first;
    if (first == text.size() || text[first] == '#') continue;
    line = {text, number_};
    return true;
  }
  return false;
}

std::size_t LineCursor::remaining_lines() const {
  std::size_t count = 1;
  for (const char* p = p_; p < end_;) {
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end_ - p)));
    if (!nl) break;
    ++count;
    p = nl + 1;
  }
  return count;
}

std::string_view first_content_line(std::string_view content) {
  LineCursor cursor(content);
  Line first;
  return cursor.next(first) ? first.text : std::string_view{};
}

// ---------------------------------------------------------------- cells

char choose_separator(std::string_view first_line, bool comma_allowed, bool tabs_before_blanks) {
  if (first_line.find(';') != std::string_view::npos) return ';';
  if (comma_allowed && first_line.find(',') != std::string_view::npos) return ',';
  if (tabs_before_blanks) return first_line.find('\t') != std::string_view::npos ? '\t' : ',';
  return kBlanks;
}

std::string separator_name(char sep) {
  return sep == kBlanks ? "blanks" : sep == '\t' ? "tabs" : std::string("'") + sep + "'";
}

std::vector<std::string> split_cells(std::string_view line, char sep) {
  std::vector<std::string> cells;
  for_each_cell(line, sep, [&](std::size_t, std::string_view cell) {
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = cell.substr(1, cell.size() - 2);
    cells.emplace_back(cell);
  });
  return cells;
}

NumberStatus parse_number(std::string_view cell, double& out) {
  // A quoted number ("0.25", as spreadsheets and pandas' QUOTE_ALL write it) is the number.
  if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = cell.substr(1, cell.size() - 2);
  const char* first = cell.data();
  const char* last = first + cell.size();
  if (first != last && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, out);
  if (ec == std::errc::result_out_of_range && ptr == last) return NumberStatus::not_finite;
  if (ec != std::errc{} || ptr != last || first == last) return NumberStatus::not_a_number;
  if (!std::isfinite(out)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

// ---------------------------------------------------------------- header names

std::optional<units::Unit> lookup_unit(std::string_view symbol) {
  try {
    return units::find_unit(symbol);
  } catch (const InputError&) {
    return std::nullopt;
  }
}

namespace {

// "name [unit]" or "name (unit)", the bracket matched from the end; nullopt when the
// name does not end in a closed bracket.
std::optional<HeaderName> bracketed(std::string_view name) {
  for (const auto& [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
    if (name.empty() || name.back() != close) continue;
    int depth = 0;
    for (std::size_t i = name.size(); i-- > 0;) {
      if (name[i] == close) ++depth;
      if (name[i] == open && --depth == 0) {
        const std::string_view unit = trim_cell(name.substr(i + 1, name.size() - i - 2));
        return HeaderName{std::string(trim_cell(name.substr(0, i))), std::string(unit), lookup_unit(unit)};
      }
    }
  }
  return std::nullopt;
}

// "x_rad_s" (two tokens joined by '/'), "deg_h" (the whole name so), "x_dps" (one).
std::optional<HeaderName> underscored(std::string_view name) {
  const std::size_t last = name.rfind('_');
  if (last == std::string_view::npos) return std::nullopt;
  const std::size_t before = last == 0 ? std::string_view::npos : name.rfind('_', last - 1);
  const std::size_t two_at = before != std::string_view::npos ? before + 1 : last > 0 ? 0 : std::string_view::npos;
  if (two_at != std::string_view::npos) {
    std::string two(name.substr(two_at));
    two[last - two_at] = '/';
    if (auto unit = lookup_unit(two)) return HeaderName{std::string(name.substr(0, two_at == 0 ? 0 : two_at - 1)), two, unit};
  }
  if (auto unit = lookup_unit(name.substr(last + 1)))
    return HeaderName{std::string(name.substr(0, last)), std::string(name.substr(last + 1)), unit};
  return std::nullopt;
}

}  // namespace

HeaderName header_name(std::string_view name) {
  name = trim_cell(name);
  // A known unit in brackets first; then the underscore forms ("x_deg/sqrt(h)" ends in
  // a bracket that holds no unit); an unknown bracketed unit is kept as written.
  const std::optional<HeaderName> in_brackets = bracketed(name);
  if (in_brackets && in_brackets->unit) return *in_brackets;
  if (auto split = underscored(name)) return *split;
  return in_brackets ? *in_brackets : HeaderName{std::string(name), "", std::nullopt};
}

}  // namespace gyronoise::io::detail
