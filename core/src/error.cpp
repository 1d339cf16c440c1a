#include "gyronoise/core/error.hpp"

#include "gyronoise/core/text.hpp"

namespace gyronoise {

// The last guard of the message rule (README, "Exit codes"): whatever a caller put in the
// context (a 100 kB path, a terminal escape in a file name) is quoted escaped and cut.
// Callers cut values to about 80 characters themselves; these limits only catch what
// slipped through, and leave room for a long but real path.
std::string format_error(const ErrorContext& c, const std::string& rule) {
  constexpr std::size_t kMaxSource = 300, kMaxKey = 200, kMaxValue = 300;
  std::string out;
  if (!c.source.empty()) out += text::shown(c.source, kMaxSource);
  if (c.line > 0) out += (out.empty() ? "line " : ":") + std::to_string(c.line);
  if (!out.empty()) out += ": ";
  if (!c.key.empty()) out += "'" + text::shown(c.key, kMaxKey) + "': ";
  if (!c.value.empty()) out += "value '" + text::shown(c.value, kMaxValue) + "': ";
  return out + rule;
}

InputError::InputError(const std::string& rule, ErrorContext context)
    : std::runtime_error(format_error(context, rule)), context_(std::move(context)), rule_(rule) {}

void precondition_failed(const char* expression, std::source_location where) {
  throw std::logic_error(std::string("gyronoise precondition failed: ") + expression + " at " +
                         where.file_name() + ":" + std::to_string(where.line()));
}

}  // namespace gyronoise
