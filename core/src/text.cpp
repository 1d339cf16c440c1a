#include "gyronoise/core/text.hpp"

#include <array>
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

}  // namespace gyronoise::text
