#pragma once
// Text helpers shared by every layer that quotes user input in a message.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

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

}  // namespace gyronoise::text
