#pragma once
// The text helpers every layer shares: quoting user input in a message, numbers as
// messages and output files print them, ASCII case, and comma-separated option lists.
// One home for each (ARCHITECTURE.md, "Inputs are bounded and named").
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/core/error.hpp"

namespace gyronoise::text {

/// Length (2..4) of the valid UTF-8 sequence that starts at s[i], or 0 when the bytes
/// there are not one (a stray continuation byte, an overlong form, a UTF-16 surrogate,
/// a truncated sequence). ASCII bytes are not sequences: 0 for them too.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i);

/// A value from the input, safe to quote in a message: printable ASCII and valid UTF-8
/// kept, a tab shown as \t, every other byte as \xNN, and at most `max` characters; a
/// longer value is cut at a character boundary and ends in "... (N bytes)". The one
/// place where messages shorten what they quote (a one-line 1.7 MB file is one value).
std::string shown(std::string_view value, std::size_t max = 80);

/// A number as messages print it: the shortest text that reads back as the same double
/// (0.5, 1e-12, 1e+300), never std::to_string's fixed six decimals or a 309-digit %f.
std::string number(double value);

/// A byte count as messages print it: "2.15e+09 bytes (2.0 GiB)".
std::string bytes(std::uint64_t count);

/// Whether a positive number is written with its '+' ("+1.5", as for a bias).
enum class Sign { when_negative, always };

/// Numbers at a stated precision, exactly as printf's conversions write them (so that
/// an output file keeps its format to the byte): `digits` significant digits (%.<d>g:
/// "0.001235", "1.235e+07"), `decimals` after the point (%.<d>f: "12.5"), or the
/// exponent form with `decimals` after the point (%.<d>e: "1.2346e-04").
std::string number(double value, int digits, Sign sign = Sign::when_negative);
std::string fixed(double value, int decimals, Sign sign = Sign::when_negative);
std::string scientific(double value, int decimals);

/// ASCII lower or upper case; other bytes (UTF-8 sequences) unchanged.
std::string lower(std::string_view s);
std::string upper(std::string_view s);

/// `s` without leading and trailing spaces and tabs.
std::string_view trim(std::string_view s);

/// The items of a comma-separated option list ("N, B,K"), each trimmed of spaces and
/// tabs. The one rule of every such list: an empty item ("N,,B", "N,", "", " ") is
/// refused with InputError, `context` naming the option, the whole list as its value,
/// and `choices` (when given, "adev, oadev, ...") saying what the items may be.
std::vector<std::string> comma_list(std::string_view list, ErrorContext context,
                                    std::string_view choices = {});

}  // namespace gyronoise::text
