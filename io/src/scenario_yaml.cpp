#include "gyronoise/io/scenario_yaml.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>
#include <vector>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/core/units.hpp"
#include "gyronoise/simulator/limits.hpp"
#include "gyronoise/simulator/memory.hpp"

namespace gyronoise::io {
namespace {

using simulator::AxisSpec;
using simulator::Change;
using simulator::CoefficientChange;
using simulator::CoefficientStep;
using simulator::Scenario;
using simulator::Sinusoid;
using simulator::VibrationBurst;

// ---------------------------------------------------------------------------------
// Where things are in the file.

/// A YAML value together with the key it belongs to: its path and the key's line.
struct Field {
  YAML::Node node;
  std::string path;  ///< YAML path of the key, e.g. "timeline[2].noise.N"
  long line = 0;     ///< 1-based line of the key (of the item, for a list item)
};

long line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? 0 : static_cast<long>(mark.line) + 1;
}

std::string join(const std::vector<std::string_view>& items) {
  std::string out;
  for (auto item : items) out += (out.empty() ? "" : ", ") + std::string(item);
  return out;
}

using text::shown;

/// Scenario field paths as Scenario::validate() names them ("bursts[1].start_s") ->
/// the key in the file they were read from, so that validate()'s errors get a line.
class OriginMap {
 public:
  void add(const std::string& scenario_path, const Field& field) {
    origins_.emplace(scenario_path, field);
  }

  /// Exact match first; then the same element (e.g. "bursts[1]") with the same last
  /// name (validate() may nest differently: "bursts[1].vibration.frequency_hz" is the
  /// file's timeline[k].frequency_hz); then the nearest enclosing element.
  const Field* find(const std::string& scenario_key) const {
    if (auto it = origins_.find(scenario_key); it != origins_.end()) return &it->second;
    const std::vector<std::string> wanted = components(scenario_key);
    if (wanted.size() >= 3) {
      const Field* best = nullptr;
      std::size_t best_size = 0;
      for (const auto& [path, field] : origins_) {
        const auto have = components(path);
        if (have.size() >= 3 && have[0] == wanted[0] && have[1] == wanted[1] &&
            have.back() == wanted.back() && (!best || have.size() < best_size)) {
          best = &field;
          best_size = have.size();
        }
      }
      if (best) return best;
    }
    for (std::size_t n = wanted.size(); n-- > 1;) {
      std::string prefix;
      for (std::size_t i = 0; i < n; ++i)
        prefix += (i == 0 || wanted[i].front() == '[') ? wanted[i] : "." + wanted[i];
      if (auto it = origins_.find(prefix); it != origins_.end()) return &it->second;
    }
    return nullptr;
  }

 private:
  /// "bursts[1].noise.N" -> {"bursts", "[1]", "noise", "N"}
  static std::vector<std::string> components(const std::string& path) {
    std::vector<std::string> out;
    std::string current;
    for (char c : path) {
      if (c == '.' || c == '[') {
        if (!current.empty()) out.push_back(current);
        current = (c == '[') ? "[" : "";
      } else if (c == ']') {
        out.push_back(current + "]");
        current.clear();
      } else if (c != ' ') {
        current += c;
      }
    }
    if (!current.empty()) out.push_back(current);
    return out;
  }

  std::map<std::string, Field> origins_;
};

// ---------------------------------------------------------------------------------
// The reader: checks of the file itself, with lines.

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const Field& field, const std::string& rule) const {
    fail(field, rule, field.node.IsScalar() ? field.node.Scalar() : "");
  }
  [[noreturn]] void fail(const Field& field, const std::string& rule,
                         const std::string& value) const {
    throw InputError(rule, {.source = source_, .line = field.line, .key = shown(field.path),
                            .value = shown(value)});
  }

  const std::string& source() const { return source_; }
  OriginMap& origins() { return origins_; }
  const OriginMap& origins() const { return origins_; }

 private:
  std::string source_;
  OriginMap origins_;
};

/// A YAML mapping whose keys have been checked against the allowed set (unknown and
/// duplicate keys are errors naming their line).
class MapView {
 public:
  MapView(const Reader& reader, const Field& self, std::initializer_list<std::string_view> allowed)
      : reader_(&reader), self_(self) {
    if (!self.node.IsMap())
      reader.fail(self, "expected a mapping of keys (allowed: " + join(allowed) + ")");
    for (const auto& kv : self.node) {
      Field key{kv.first, self.path, line_of(kv.first)};
      if (!kv.first.IsScalar()) reader.fail(key, "a key must be a plain name");
      const std::string name = kv.first.Scalar();
      key.path = self.path.empty() ? name : self.path + "." + name;
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
        reader.fail(key, "unknown key; allowed here: " + join(allowed), "");
      if (const Field* first = find(name))
        reader.fail(key, "duplicate key (first given at line " + std::to_string(first->line) + ")",
                    "");
      names_.push_back(name);
      fields_.push_back(Field{kv.second, key.path, key.line});
    }
  }

  const Field* find(std::string_view name) const {
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return &fields_[i];
    return nullptr;
  }

  const Field& require(std::string_view name) const {
    if (const Field* f = find(name)) return *f;
    const std::string where = self_.path.empty() ? "the top level" : "'" + self_.path + "'";
    throw InputError("missing required key in " + shown(where),
                     {.source = reader_->source(), .line = self_.line,
                      .key = self_.path.empty() ? std::string(name)
                                                : self_.path + "." + std::string(name)});
  }

  const Field& self() const { return self_; }

 private:
  const Reader* reader_;
  Field self_;
  std::vector<std::string> names_;
  std::vector<Field> fields_;
};

std::string_view trim(std::string_view s) {
  const auto is_space = [](char c) { return c == ' ' || c == '\t'; };
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Parses a leading finite number of `text`; returns the rest (trimmed), or nullopt
/// when there is no number. Accepts a leading '+'.
std::optional<std::pair<double, std::string_view>> leading_number(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || !std::isfinite(value)) return std::nullopt;
  return std::pair{value, trim(text.substr(static_cast<std::size_t>(end - text.data())))};
}

const std::string& scalar_text(const Reader& reader, const Field& field, std::string_view expected) {
  if (!field.node.IsDefined() || field.node.IsNull()) reader.fail(field, "missing value: expected " + std::string(expected));
  if (!field.node.IsScalar()) reader.fail(field, "expected " + std::string(expected));
  return field.node.Scalar();
}

/// A plain number; `unit_in_name` says what the key's name implies ("seconds", ...).
double plain_number(const Reader& reader, const Field& field, std::string_view unit_in_name) {
  const std::string expected = "a plain number (" + std::string(unit_in_name) + ")";
  const std::string& text = scalar_text(reader, field, expected);
  const auto parsed = leading_number(text);
  if (!parsed) reader.fail(field, "not a finite number; expected " + expected);
  if (!parsed->second.empty())
    reader.fail(field, "unexpected text after the number; this key takes " + expected +
                           ", its unit is in the key's name");
  return parsed->first;
}

std::uint64_t seed_value(const Reader& reader, const Field& field) {
  const std::string& text = scalar_text(reader, field, "a non-negative integer");
  const auto seed = parse_seed(text);
  if (!seed) reader.fail(field, std::string(kSeedRule));
  return *seed;
}

/// A physical value with its unit, in SI: "1.72 deg/sqrt(h)" or {value: 1.72, unit: ...}.
double quantity(const Reader& reader, const Field& field, units::Dimension dimension) {
  const std::string known = join(units::symbols(dimension));
  const std::string example = "e.g. '1.5 " + std::string(units::symbols(dimension).front()) + "'";
  double value = 0.0;
  std::string unit;
  if (field.node.IsMap()) {
    const MapView map(reader, field, {"value", "unit"});
    value = plain_number(reader, map.require("value"), "the value, its unit under 'unit'");
    unit = scalar_text(reader, map.require("unit"), "a unit, one of: " + known);
  } else {
    const std::string& text = scalar_text(reader, field, "a value with its unit, " + example);
    const auto parsed = leading_number(text);
    if (!parsed) reader.fail(field, "expected a number followed by its unit, " + example);
    value = parsed->first;
    unit = std::string(parsed->second);
  }
  if (unit.empty())
    reader.fail(field, "missing unit; write the value with one of: " + known + " (" + example + ")");
  try {
    return units::to_si(value, units::find_unit(unit, dimension));
  } catch (const InputError& e) {
    reader.fail(field, e.rule(), unit);
  }
}

/// How a coefficient changes during an event: {factor: 3} or an absolute value with
/// its unit ("50 deg/h" or {value: 50, unit: deg/h}).
Change change(const Reader& reader, const Field& field, units::Dimension dimension) {
  if (field.node.IsMap()) {
    const MapView map(reader, field, {"factor", "value", "unit"});
    if (const Field* factor = map.find("factor")) {
      if (map.find("value") || map.find("unit"))
        reader.fail(field, "give either {factor: F} or an absolute value with its unit, not both",
                    "");
      return Change{Change::Mode::factor,
                    plain_number(reader, *factor, "a dimensionless factor")};
    }
  }
  return Change{Change::Mode::absolute, quantity(reader, field, dimension)};
}

Field item_field(const Field& list, std::size_t index) {
  const YAML::Node node = list.node[index];
  return Field{node, list.path + "[" + std::to_string(index) + "]", line_of(node)};
}

void require_sequence(const Reader& reader, const Field& field, std::string_view of_what) {
  if (!field.node.IsSequence())
    reader.fail(field, "expected a list of " + std::string(of_what) + " (lines starting with '- ')");
}

// ---------------------------------------------------------------------------------
// The schema (scenarios/README.md).

class ScenarioReader {
 public:
  explicit ScenarioReader(std::string source) : reader_(std::move(source)) {}

  Scenario read(const YAML::Node& root, const std::string& default_name) {
    const MapView top(reader_, Field{root, "", line_of(root) > 0 ? line_of(root) : 1},
                      {"name", "description", "sample_rate_hz", "duration_s", "seed", "flicker",
                       "axis_correlation", "axes", "timeline"});
    Scenario s;
    s.name = default_name;
    if (const Field* f = top.find("name")) {
      s.name = scalar_text(reader_, note("name", *f), "a name");
      if (s.name.empty()) reader_.fail(*f, "a scenario name must not be empty (it names the output directory out/<name>)");
    } else {
      check_default_name(default_name);
    }
    if (const Field* f = top.find("description"))
      s.description = scalar_text(reader_, *f, "a description");
    s.sample_rate_hz = number(top.require("sample_rate_hz"), "sample_rate_hz", "hertz");
    s.duration_s = number(top.require("duration_s"), "duration_s", "seconds");
    s.seed = seed_value(reader_, note("seed", top.require("seed")));
    if (const Field* f = top.find("flicker")) s.flicker = flicker_method(note("flicker", *f));
    if (const Field* f = top.find("axis_correlation"))
      s.axis_correlation = number(*f, "axis_correlation", "dimensionless, in [0, 1)");
    s.axes = axes(note("axes", top.require("axes")));
    if (const Field* f = top.find("timeline")) timeline(note("timeline", *f), s);
    return s;
  }

  const Reader& reader() const { return reader_; }

 private:
  /// Without a `name` key the scenario is named after the file's stem, which must then
  /// pass the same rule (a file "...yaml" would otherwise name the directory out/..).
  void check_default_name(const std::string& stem) const {
    try {
      simulator::validate_scenario_name(stem);
    } catch (const InputError& e) {
      throw InputError(e.rule() + "; the file has no 'name' key, so its stem would be the name: add a 'name' key",
                       {.source = reader_.source(), .key = "name", .value = shown(stem)});
    }
  }

  /// Records where a Scenario field came from; returns the field for chaining.
  const Field& note(const std::string& scenario_path, const Field& field) {
    reader_.origins().add(scenario_path, field);
    return field;
  }

  double number(const Field& field, const std::string& scenario_path, std::string_view unit) {
    return plain_number(reader_, note(scenario_path, field), unit);
  }
  double physical(const Field& field, const std::string& scenario_path, units::Dimension dim) {
    return quantity(reader_, note(scenario_path, field), dim);
  }

  simulator::FlickerMethod flicker_method(const Field& field) {
    const std::string& text = scalar_text(reader_, field, "exact or streaming");
    if (text == "exact") return simulator::FlickerMethod::exact;
    if (text == "streaming") return simulator::FlickerMethod::streaming;
    reader_.fail(field, "unknown flicker method; expected exact or streaming");
  }

  std::vector<AxisSpec> axes(const Field& list) {
    require_sequence(reader_, list, "axes");
    std::vector<AxisSpec> out;
    for (std::size_t i = 0; i < list.node.size(); ++i)
      out.push_back(axis(item_field(list, i), "axes[" + std::to_string(i) + "]"));
    return out;
  }

  AxisSpec axis(const Field& item, const std::string& at) {
    note(at, item);
    const MapView map(reader_, item,
                      {"name", "noise", "gauss_markov", "bias", "quantizer_step", "vibration"});
    AxisSpec a;
    a.name = axis_name(note(at + ".name", map.require("name")));
    if (const Field* f = map.find("noise")) a.coefficients = coefficients(*f, at + ".coefficients");
    if (const Field* f = map.find("gauss_markov")) a.gauss_markov = gauss_markov(*f, at + ".gauss_markov");
    if (const Field* f = map.find("bias")) a.bias = physical(*f, at + ".bias", units::Dimension::rate);
    if (const Field* f = map.find("quantizer_step"))
      a.quantizer_step = physical(*f, at + ".quantizer_step", units::Dimension::angle);
    if (const Field* f = map.find("vibration")) {
      require_sequence(reader_, note(at + ".vibration", *f), "vibrations");
      for (std::size_t j = 0; j < f->node.size(); ++j)
        a.vibration.push_back(sinusoid(item_field(*f, j), at + ".vibration[" + std::to_string(j) + "]"));
    }
    return a;
  }

  /// Axis names become CSV column names (rate_<axis>_<unit>) and file names
  /// (data_<axis>.f64), so they are restricted to letters and digits: an underscore
  /// would make the unit suffix of a column ambiguous.
  std::string axis_name(const Field& field) {
    const std::string& name = scalar_text(reader_, field, "an axis name");
    const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    });
    if (!ok)
      reader_.fail(field, "an axis name may hold only letters and digits (it becomes the CSV "
                          "column rate_<axis>_<unit> and the file name data_<axis>.f64)");
    return name;
  }

  NoiseCoefficients coefficients(const Field& field, const std::string& at) {
    note(at, field);
    const MapView map(reader_, field, {"Q", "N", "B", "K", "R"});
    NoiseCoefficients c;
    for (NoiseTerm term : kAllTerms)
      if (const Field* f = map.find(symbol(term)))
        c[term] = physical(*f, at + "." + std::string(symbol(term)), dimension(term));
    return c;
  }

  GaussMarkov gauss_markov(const Field& field, const std::string& at) {
    note(at, field);
    const MapView map(reader_, field, {"sigma", "correlation_time_s"});
    GaussMarkov gm;
    gm.sigma = physical(map.require("sigma"), at + ".sigma", units::Dimension::rate);
    const Field& t = map.require("correlation_time_s");
    note(at + ".correlation_time", t);
    gm.correlation_time = number(t, at + ".correlation_time_s", "seconds");
    return gm;
  }

  Sinusoid sinusoid(const Field& item, const std::string& at) {
    note(at, item);
    const MapView map(reader_, item, {"frequency_hz", "amplitude", "phase_rad"});
    Sinusoid v;
    v.frequency_hz = number(map.require("frequency_hz"), at + ".frequency_hz", "hertz");
    v.amplitude = physical(map.require("amplitude"), at + ".amplitude", units::Dimension::rate);
    if (const Field* f = map.find("phase_rad")) v.phase_rad = number(*f, at + ".phase_rad", "radians");
    return v;
  }

  CoefficientChange noise_change(const Field& field, const std::string& at) {
    note(at, field);
    const MapView map(reader_, field, {"Q", "N", "B", "K", "R", "gauss_markov_sigma"});
    CoefficientChange c;
    for (NoiseTerm term : kAllTerms) {
      if (const Field* f = map.find(symbol(term))) {
        const std::string path = at + "." + std::string(symbol(term));
        note(at + ".terms[" + std::to_string(static_cast<int>(term)) + "]", *f);
        c.terms[static_cast<std::size_t>(term)] = change(reader_, note(path, *f), dimension(term));
      }
    }
    if (const Field* f = map.find("gauss_markov_sigma"))
      c.gauss_markov_sigma =
          change(reader_, note(at + ".gauss_markov_sigma", *f), units::Dimension::rate);
    return c;
  }

  std::vector<std::string> axis_list(const Field& field, const std::string& at) {
    require_sequence(reader_, note(at, field), "axis names");
    std::vector<std::string> names;
    for (std::size_t i = 0; i < field.node.size(); ++i) {
      const Field item = item_field(field, i);
      names.push_back(scalar_text(reader_, note(at + "[" + std::to_string(i) + "]", item), "an axis name"));
    }
    return names;
  }

  void timeline(const Field& list, Scenario& s) {
    require_sequence(reader_, list, "events");
    for (std::size_t k = 0; k < list.node.size(); ++k) {
      const Field item = item_field(list, k);
      if (!item.node.IsMap()) reader_.fail(item, "an event is a mapping with a 'type' key");
      const YAML::Node type_node = item.node["type"];
      const Field type{type_node, item.path + ".type", type_node ? line_of(type_node) : item.line};
      const std::string& kind =
          type_node ? scalar_text(reader_, type, "burst, step or ramp") : std::string();
      if (kind == "burst") {
        s.bursts.push_back(burst(item, "bursts[" + std::to_string(s.bursts.size()) + "]"));
      } else if (kind == "step" || kind == "ramp") {
        const std::string at = "steps[" + std::to_string(s.steps.size()) + "]";
        s.steps.push_back(kind == "step" ? step(item, at) : ramp(item, at));
      } else if (!type_node) {
        reader_.fail(item, "missing required key 'type' (burst, step or ramp)", "");
      } else {
        reader_.fail(type, "unknown event type; expected burst, step or ramp");
      }
    }
  }

  VibrationBurst burst(const Field& item, const std::string& at) {
    note(at, item);
    const MapView map(reader_, item,
                      {"type", "start_s", "duration_s", "frequency_hz", "amplitude", "ramp_s",
                       "axes", "noise"});
    VibrationBurst b;
    b.start_s = number(map.require("start_s"), at + ".start_s", "seconds");
    b.duration_s = number(map.require("duration_s"), at + ".duration_s", "seconds");
    const Field& f = map.require("frequency_hz");
    note(at + ".frequency_hz", f);
    b.vibration.frequency_hz = number(f, at + ".vibration.frequency_hz", "hertz");
    const Field& a = map.require("amplitude");
    note(at + ".amplitude", a);
    b.vibration.amplitude = physical(a, at + ".vibration.amplitude", units::Dimension::rate);
    if (const Field* r = map.find("ramp_s")) b.ramp_s = number(*r, at + ".ramp_s", "seconds");
    if (const Field* x = map.find("axes")) b.axes = axis_list(*x, at + ".axes");
    if (const Field* n = map.find("noise")) b.noise = noise_change(*n, at + ".noise");
    return b;
  }

  CoefficientStep step(const Field& item, const std::string& at) {
    note(at, item);
    const MapView map(reader_, item, {"type", "time_s", "ramp_s", "axes", "noise"});
    CoefficientStep st;
    st.time_s = number(map.require("time_s"), at + ".time_s", "seconds");
    if (const Field* r = map.find("ramp_s")) st.ramp_s = number(*r, at + ".ramp_s", "seconds");
    if (const Field* x = map.find("axes")) st.axes = axis_list(*x, at + ".axes");
    st.change = noise_change(map.require("noise"), at + ".change");
    return st;
  }

  /// A coefficient ramp: a step whose change is spread linearly over
  /// [start_s, start_s + duration_s].
  CoefficientStep ramp(const Field& item, const std::string& at) {
    note(at, item);
    const MapView map(reader_, item, {"type", "start_s", "duration_s", "axes", "noise"});
    CoefficientStep st;
    st.time_s = number(map.require("start_s"), at + ".time_s", "seconds");
    st.ramp_s = number(map.require("duration_s"), at + ".ramp_s", "seconds");
    if (const Field* x = map.find("axes")) st.axes = axis_list(*x, at + ".axes");
    st.change = noise_change(map.require("noise"), at + ".change");
    return st;
  }

  Reader reader_;
};

/// What the text is when it is not UTF-8 YAML, named with what to do; checked before
/// the YAML parser sees it (which would echo raw bytes or stop at a NUL).
void check_text(std::string_view content, const std::string& source) {
  auto refuse = [&](const std::string& rule, long line = 0) {
    throw InputError(rule + "; a scenario is a YAML text file in UTF-8 (scenarios/README.md)",
                     {.source = source, .line = line});
  };
  auto starts = [&](std::string_view magic) { return content.substr(0, magic.size()) == magic; };
  if (starts("\x1f\x8b")) refuse("the file is gzip-compressed: decompress it first (gunzip)");
  if (starts("\xfd" "7zXZ") || starts("BZh") || starts("\x28\xb5\x2f\xfd") || starts("PK\x03\x04"))
    refuse("the file is compressed or an archive (xz, bzip2, zstd or zip): extract the YAML file first");
  if (starts("\xff\xfe") || starts("\xfe\xff")) refuse("the file is UTF-16 text (byte-order mark): convert it to UTF-8 (iconv -f UTF-16 -t UTF-8)");
  long line = 1;
  for (std::size_t i = 0; i < content.size();) {
    const auto c = static_cast<unsigned char>(content[i]);
    if (c == '\n') ++line;
    if (c == 0)
      refuse("the file holds a NUL byte at offset " + std::to_string(i) +
                 ": it is binary data or UTF-16/UTF-32 text, not UTF-8",
             line);
    if (c < 0x80) {
      ++i;
      continue;
    }
    const std::size_t length = text::utf8_sequence_length(content, i);
    const bool ok = length > 0;
    if (!ok) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02x", c);
      refuse("the file is not UTF-8 text: invalid byte " + std::string(byte) + " at offset " + std::to_string(i) +
                 " (Latin-1 or another encoding? convert it: iconv -t UTF-8)",
             line);
    }
    i += length;
  }
}

/// A first pass over the YAML events, before any node is built: the nesting depth, the
/// size the document expands to when every alias is replaced by its anchor's content
/// (what the reader would visit), and the number of documents.
class ExpansionCheck : public YAML::EventHandler {
 public:
  explicit ExpansionCheck(const std::string& source) : source_(source) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      fail(mark, "the file holds more than one YAML document (a second '---'): a scenario is one document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    add(mark, anchor < sizes_.size() ? std::max<std::uint64_t>(sizes_[anchor], 1) : 1);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    leaf(mark, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnMapEnd() override { close(); }
  std::uint64_t nodes() const { return total_; }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::uint64_t first;  ///< total_ when it opened
  };
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& rule) const {
    throw InputError(rule, {.source = source_, .line = mark.is_null() ? 0 : mark.line + 1});
  }
  void add(const YAML::Mark& mark, std::uint64_t nodes) {
    total_ += nodes;
    if (total_ > kMaxScenarioNodes)
      fail(mark, "the file expands to more than " + std::to_string(kMaxScenarioNodes) +
                     " YAML nodes (each alias '*name' counts as the whole content of its anchor '&name'): "
                     "a scenario is far smaller; nested aliases multiply (\"billion laughs\")");
  }
  void remember(YAML::anchor_t anchor, std::uint64_t nodes) {
    if (anchor == 0) return;
    if (sizes_.size() <= anchor) sizes_.resize(anchor + 1, 0);
    sizes_[anchor] = nodes;
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    add(mark, 1);
    remember(anchor, 1);
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (open_.size() >= static_cast<std::size_t>(kMaxScenarioDepth))
      fail(mark, "the YAML nests deeper than " + std::to_string(kMaxScenarioDepth) + " levels: a scenario needs 5");
    open_.push_back({anchor, total_});
    add(mark, 1);
  }
  void close() {
    if (open_.empty()) return;
    const Open o = open_.back();
    open_.pop_back();
    remember(o.anchor, total_ - o.first);
  }

  const std::string& source_;
  std::vector<Open> open_;
  std::vector<std::uint64_t> sizes_;  ///< expanded nodes per anchor id
  std::uint64_t total_ = 0;
  int documents_ = 0;
};

YAML::Node load_yaml(std::string_view text, const std::string& source) {
  try {
    {
      std::istringstream in{std::string(text)};
      YAML::Parser parser(in);
      ExpansionCheck check(source);
      while (parser.HandleNextDocument(check)) {
      }
      // yaml-cpp's node tree, measured at ~480 bytes a node: refused before it is built
      // when it would not fit (counting an alias's nodes again over-estimates, safely).
      constexpr std::uint64_t kBytesPerNode = 512;
      const simulator::AvailableMemory available = simulator::available_memory();
      if (check.nodes() * kBytesPerNode > available.bytes)
        throw InputError("the file's " + std::to_string(check.nodes()) + " YAML nodes need about " +
                             std::to_string(check.nodes() * kBytesPerNode) + " bytes to load, more than the " +
                             std::to_string(available.bytes) + " available (limited by " + available.limited_by + ")",
                         {.source = source});
    }
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    throw InputError("YAML syntax error: " + shown(e.msg),
                     {.source = source, .line = e.mark.is_null() ? 0 : e.mark.line + 1});
  }
}

std::string format_seconds(double seconds) {
  std::ostringstream out;
  out << seconds;
  return out.str();
}

/// A value as the user wrote it: "-18.89 deg/h" for a scalar or a {value, unit} map.
std::string written_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsMap() && node["value"] && node["value"].IsScalar()) {
    std::string text = node["value"].Scalar();
    if (node["unit"] && node["unit"].IsScalar()) text += " " + node["unit"].Scalar();
    return text;
  }
  return "";
}

/// A --duration that breaks duration_s's own rule is wrong on the command line alone.
void check_duration_override(const ScenarioOverrides& o) {
  if (!o.duration_s) return;
  const double d = *o.duration_s;
  if (!(std::isfinite(d) && d > 0.0 && d <= simulator::limits::kMaxDurationS))
    throw UsageError("--duration: value '" + format_seconds(d) + "': must be a finite number of seconds in (0, " +
                     format_seconds(simulator::limits::kMaxDurationS) + "]");
}

/// Runs Scenario::validate() (and the memory check when asked) and gives its error the
/// file, line and YAML path of the key it names; an error on duration_s while
/// --duration overrides it names the option and its value instead.
void validate_with_origins(const Scenario& s, const Reader& reader, const ScenarioOverrides& o) {
  try {
    s.validate();
    if (o.memory) simulator::check_memory(s, *o.memory);
    if (o.check) o.check(s);
  } catch (const InputError& e) {
    if (o.duration_s && e.context().key == "duration_s")
      throw InputError(e.rule() + " (the scenario's duration_s is overridden by --duration)",
                       {.source = "--duration", .value = format_seconds(*o.duration_s)});
    const Field* origin = reader.origins().find(e.context().key);
    std::string rule = e.rule();
    if (o.duration_s)
      rule += "; note: duration_s was overridden to " + format_seconds(*o.duration_s) +
              " s (--duration)";
    // The value as written in the file ("-18.89 deg/h"), not validate()'s SI number.
    const std::string written = origin ? written_text(origin->node) : "";
    throw InputError(rule, {.source = reader.source(),
                            .line = origin ? origin->line : 0,
                            .key = shown(origin ? origin->path : e.context().key),
                            .value = shown(written.empty() ? e.context().value : written)});
  }
}

}  // namespace

std::optional<std::uint64_t> parse_seed(std::string_view text) {
  if (text.empty() || !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

Scenario parse_scenario_yaml(std::string_view yaml_text, const std::string& source,
                             const ScenarioOverrides& overrides) {
  check_duration_override(overrides);
  if (yaml_text.size() > kMaxScenarioFileBytes)
    throw InputError("the scenario text is " + std::to_string(yaml_text.size()) + " bytes, more than the " +
                         std::to_string(kMaxScenarioFileBytes >> 20) + " MiB a scenario file may hold",
                     {.source = source});
  check_text(yaml_text, source);
  const YAML::Node root = load_yaml(yaml_text, source);
  if (!root.IsDefined() || root.IsNull())
    throw InputError("the scenario file is empty (no YAML content)", {.source = source, .line = 1});
  ScenarioReader reader(source);
  Scenario s;
  try {
    s = reader.read(root, std::filesystem::path(source).stem().string());
  } catch (const YAML::Exception& e) {  // yaml-cpp's own conversions, should any escape
    throw InputError(shown(e.msg), {.source = source, .line = e.mark.is_null() ? 0 : e.mark.line + 1});
  }
  if (overrides.seed) s.seed = *overrides.seed;
  if (overrides.duration_s) s.duration_s = *overrides.duration_s;
  validate_with_origins(s, reader.reader(), overrides);
  return s;
}

Scenario read_scenario_file(const std::filesystem::path& path, const ScenarioOverrides& overrides) {
  check_duration_override(overrides);  // the command line first: exit 2 before any file
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw InputError("cannot open the scenario file" + (ec ? ": " + ec.message() : std::string(": no such file")),
                     {.source = name});
  if (std::filesystem::is_directory(status))
    throw InputError("is a directory, not a scenario file (give the path of a .yaml file)", {.source = name});
  if (std::filesystem::is_regular_file(status)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxScenarioFileBytes)
      throw InputError("the scenario file is " + std::to_string(size) + " bytes, more than the " +
                           std::to_string(kMaxScenarioFileBytes >> 20) + " MiB a scenario file may hold (is it a "
                           "record? records go to 'gyronoise allan' or 'fit')",
                       {.source = name});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open the scenario file", {.source = name});
  // Read at most one block past the limit: a pipe or device has no size to check first.
  std::string text;
  char block[1 << 16];
  while (text.size() <= kMaxScenarioFileBytes && in.read(block, sizeof block).gcount() > 0)
    text.append(block, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError("cannot read the scenario file", {.source = name});
  if (text.size() > kMaxScenarioFileBytes)
    throw InputError("the scenario input is more than the " + std::to_string(kMaxScenarioFileBytes >> 20) +
                         " MiB a scenario file may hold",
                     {.source = name});
  return parse_scenario_yaml(text, name, overrides);
}

}  // namespace gyronoise::io
