#include "gyronoise/core/text.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cstdio>

namespace gyronoise::text {

std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto u = static_cast<unsigned char>(s[i]);
  const std::size_t n = u >= 0xC2 && u <= 0xDF ? 2 : u >= 0xE0 && u <= 0xEF ? 3 : u >= 0xF0 && u <= 0xF4 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  const auto u1 = static_cast<unsigned char>(s[i + 1]);
  if (n == 3 && ((u == 0xE0 && u1 < 0xA0) || (u == 0xED && u1 >= 0xA0))) return 0;  // overlong; surrogates
  if (n == 4 && ((u == 0xF0 && u1 < 0x90) || (u == 0xF4 && u1 >= 0x90))) return 0;  // overlong; > U+10FFFF
  return n;
}

std::string shown(std::string_view value, std::size_t max) {
  std::string out;
  std::size_t i = 0;
  for (; i < value.size() && out.size() < max; ++i) {
    const auto u = static_cast<unsigned char>(value[i]);
    if (u >= 0x20 && u < 0x7f) {
      out += value[i];
    } else if (const std::size_t n = u >= 0x80 ? utf8_sequence_length(value, i) : 0; n > 0) {
      out.append(value.substr(i, n));
      i += n - 1;
    } else if (u == '\t') {
      out += "\\t";
    } else {
      std::array<char, 8> hex{};
      std::snprintf(hex.data(), hex.size(), "\\x%02X", u);
      out += hex.data();
    }
  }
  if (i < value.size()) out += "... (" + std::to_string(value.size()) + " bytes)";
  return out;
}

std::string number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return ec == std::errc{} ? std::string(buffer.data(), end) : std::to_string(value);
}

std::string bytes(std::uint64_t count) {
  char buf[64];
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double v = static_cast<double>(count);
  int u = 0;
  while (v >= 1024.0 && u < 6) {
    v /= 1024.0;
    ++u;
  }
  std::snprintf(buf, sizeof buf, "%.3g bytes (%.1f %s)", static_cast<double>(count), v, units[u]);
  return buf;
}

namespace {

// printf's conversion `spec` ('g', 'f' or 'e') of `value` at `precision`.
std::string printed(double value, int precision, char spec, Sign sign) {
  const std::string format = std::string(sign == Sign::always ? "%+" : "%") + ".*" + spec;
  const int n = std::snprintf(nullptr, 0, format.c_str(), precision, value);
  std::string out(static_cast<std::size_t>(n > 0 ? n : 0), '\0');
  std::snprintf(out.data(), out.size() + 1, format.c_str(), precision, value);
  return out;
}

template <class F>
std::string mapped(std::string_view s, F&& f) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(f(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::string number(double value, int digits, Sign sign) { return printed(value, digits, 'g', sign); }
std::string fixed(double value, int decimals, Sign sign) { return printed(value, decimals, 'f', sign); }
std::string scientific(double value, int decimals) { return printed(value, decimals, 'e', Sign::when_negative); }

// The C locale's tables: the project never sets another locale, and bytes >= 0x80 stay.
std::string lower(std::string_view s) { return mapped(s, [](unsigned char c) { return std::tolower(c); }); }
std::string upper(std::string_view s) { return mapped(s, [](unsigned char c) { return std::toupper(c); }); }

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string> comma_list(std::string_view list, ErrorContext context, std::string_view choices) {
  std::vector<std::string> items;
  for (std::size_t start = 0;;) {
    const std::size_t comma = list.find(',', start);
    const std::string_view item = trim(list.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (item.empty()) {
      context.value = std::string(list);
      throw InputError(std::string(trim(list).empty() ? "an empty list" : "an empty item in the comma-separated list") +
                           (choices.empty() ? "" : "; give one or more of " + std::string(choices)),
                       std::move(context));
    }
    items.emplace_back(item);
    if (comma == std::string_view::npos) return items;
    start = comma + 1;
  }
}

}  // namespace gyronoise::text
