#include "gyronoise/io/truth_json.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <fstream>
#include <sstream>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/atomic_file.hpp"

namespace gyronoise::io {
namespace {

// ordered_json keeps the keys in the order written, so the file reads top-down.
using json = nlohmann::ordered_json;
using simulator::AxisTruth;
using simulator::ExpectedAdev;
using simulator::Truth;
using simulator::TruthBurst;
using simulator::TruthSegment;

/// Per noise term: the key of its SI value and of its conventional value.
struct TermKeys {
  NoiseTerm term;
  const char* si;
  const char* conventional;
};
constexpr std::array<TermKeys, 5> kTermKeys{{
    {NoiseTerm::Q, "Q_rad", "Q_arcsec"},
    {NoiseTerm::N, "N_rad_per_sqrt_s", "N_deg_per_sqrt_h"},
    {NoiseTerm::B, "B_rad_per_s", "B_deg_per_h"},
    {NoiseTerm::K, "K_rad_per_s_sqrt_s", "K_deg_per_h_sqrt_h"},
    {NoiseTerm::R, "R_rad_per_s2", "R_deg_per_h2"},
}};

/// The first number in `node` that is not finite, as its JSON path ("" when none).
/// nlohmann would write NaN and infinity as null, which would not read back.
std::string first_non_finite(const json& node, const std::string& path, double& value) {
  if (node.is_number_float() && !std::isfinite(node.get<double>())) {
    value = node.get<double>();
    return path.empty() ? "/" : path;
  }
  if (node.is_object())
    for (const auto& [key, item] : node.items())
      if (auto found = first_non_finite(item, path + "/" + key, value); !found.empty()) return found;
  if (node.is_array())
    for (std::size_t i = 0; i < node.size(); ++i)
      if (auto found = first_non_finite(node[i], path + "/" + std::to_string(i), value); !found.empty())
        return found;
  return {};
}

void require_finite(const json& root) {
  double value = 0;
  const std::string path = first_non_finite(root, "", value);
  if (!path.empty())
    throw InputError("the truth value is not a finite number: the scenario's values are too large to be "
                     "represented; nothing was written",
                     {.key = path, .value = std::to_string(value)});
}

std::string crc32_text(std::uint32_t crc) {
  std::array<char, 9> text{};
  std::snprintf(text.data(), text.size(), "%08x", crc);
  return text.data();
}

std::uint32_t parse_crc32(const std::string& text) {
  if (text.size() != 8 || text.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::invalid_argument(text);
  return static_cast<std::uint32_t>(std::stoul(text, nullptr, 16));
}

/// quantized: the axis has a real quantizer, whose dithered form each point bounds.
json expected_adev_json(const std::vector<ExpectedAdev>& points, bool quantized) {
  json out = json::array();
  for (const auto& p : points) {
    json point{{"tau_s", p.tau_s}, {"m", p.m}, {"adev_rad_per_s", p.adev}};
    if (quantized) point["quantizer_bound_rel"] = p.quantizer_bound;
    out.push_back(point);
  }
  return out;
}

json segment_json(const TruthSegment& seg, bool quantized) {
  json out{{"start_s", seg.start_s},
           {"end_s", seg.end_s},
           {"stationary", seg.stationary},
           {"in_burst", seg.in_burst}};
  for (const auto& k : kTermKeys) out[k.si] = seg.coefficients[k.term];
  for (const auto& k : kTermKeys)
    out[k.conventional] = to_conventional(k.term, seg.coefficients[k.term]);
  out["gauss_markov_sigma_rad_per_s"] = seg.gauss_markov.sigma;
  out["gauss_markov_correlation_time_s"] = seg.gauss_markov.correlation_time;
  out["vibration_amplitude_rad_per_s"] = seg.vibration_amplitude;
  out["vibration_frequency_hz"] = seg.vibration_frequency_hz;
  out["expected_adev"] = expected_adev_json(seg.expected_adev, quantized);
  return out;
}

json axis_json(const AxisTruth& axis) {
  json segments = json::array();
  const bool quantized = axis.quantizer_step > 0.0;
  for (const auto& seg : axis.segments) segments.push_back(segment_json(seg, quantized));
  json out{{"name", axis.name}, {"bias_rad_per_s", axis.bias}};
  if (quantized) {
    out["quantizer_step_rad"] = axis.quantizer_step;
    out["quantizer_model"] = std::string(kQuantizerModel);
  }
  out["segments"] = segments;
  return out;
}

json burst_json(const TruthBurst& b) {
  return {{"start_s", b.start_s},         {"end_s", b.end_s},
          {"frequency_hz", b.frequency_hz}, {"amplitude_rad_per_s", b.amplitude},
          {"ramp_s", b.ramp_s},           {"axes", b.axes}};
}

json record_json(const RecordFiles& record) {
  json files = json::array();
  for (const auto& f : record.files)
  {
    json entry{{"axis", f.axis}, {"path", f.path}, {"column", f.column}};
    if (f.size_bytes) entry["size_bytes"] = *f.size_bytes;
    if (f.crc32) entry["crc32"] = crc32_text(*f.crc32);
    files.push_back(entry);
  }
  return {{"format", record.format}, {"unit", record.unit}, {"files", files}};
}

// ---------------------------------------------------------------------------------
// Reading, with the JSON path of every key in the errors.

class JsonNode {
 public:
  JsonNode(const json& value, std::string path, const std::string& source)
      : value_(&value), path_(std::move(path)), source_(&source) {}

  [[noreturn]] void fail(const std::string& rule) const {
    throw InputError(rule, {.source = *source_, .key = path_.empty() ? "/" : path_});
  }

  bool has(const char* key) const { return value_->is_object() && value_->contains(key); }

  JsonNode at(const char* key) const {
    if (!value_->is_object()) fail("expected a JSON object");
    const auto it = value_->find(key);
    if (it == value_->end())
      throw InputError("missing required key", {.source = *source_, .key = path_ + "/" + key});
    return JsonNode(*it, path_ + "/" + key, *source_);
  }

  std::vector<JsonNode> items() const {
    if (!value_->is_array()) fail("expected a JSON array");
    std::vector<JsonNode> out;
    for (std::size_t i = 0; i < value_->size(); ++i)
      out.emplace_back((*value_)[i], path_ + "/" + std::to_string(i), *source_);
    return out;
  }

  double number() const {
    if (!value_->is_number()) fail("expected a number");
    const double v = value_->get<double>();
    if (!std::isfinite(v)) fail("expected a finite number");
    return v;
  }
  std::uint64_t unsigned_integer() const {
    if (!value_->is_number_unsigned()) fail("expected a non-negative integer");
    return value_->get<std::uint64_t>();
  }
  long integer() const {
    if (!value_->is_number_integer()) fail("expected an integer");
    return value_->get<long>();
  }
  bool boolean() const {
    if (!value_->is_boolean()) fail("expected true or false");
    return value_->get<bool>();
  }
  std::string string() const {
    if (!value_->is_string()) fail("expected a string");
    return value_->get<std::string>();
  }
  std::vector<std::string> strings() const {
    std::vector<std::string> out;
    for (const auto& item : items()) out.push_back(item.string());
    return out;
  }

 private:
  const json* value_;
  std::string path_;
  const std::string* source_;
};

/// The conventional values are redundant; a hand edit that changes one but not the
/// other is caught here. 1e-9 relative admits values re-typed with 10 digits.
void check_conventional(const JsonNode& seg, const TermKeys& k, double si) {
  const JsonNode node = seg.at(k.conventional);
  const double written = node.number();
  const double expected = to_conventional(k.term, si);
  if (std::abs(written - expected) > 1e-9 * std::max(std::abs(written), std::abs(expected)))
    node.fail("disagrees with " + std::string(k.si) + " (which gives " + std::to_string(expected) +
              " " + std::string(conventional_unit_symbol(k.term)) + ")");
}

TruthSegment read_segment(const JsonNode& node) {
  TruthSegment seg;
  seg.start_s = node.at("start_s").number();
  seg.end_s = node.at("end_s").number();
  seg.stationary = node.at("stationary").boolean();
  seg.in_burst = node.at("in_burst").boolean();
  for (const auto& k : kTermKeys) {
    seg.coefficients[k.term] = node.at(k.si).number();
    check_conventional(node, k, seg.coefficients[k.term]);
  }
  seg.gauss_markov.sigma = node.at("gauss_markov_sigma_rad_per_s").number();
  seg.gauss_markov.correlation_time = node.at("gauss_markov_correlation_time_s").number();
  seg.vibration_amplitude = node.at("vibration_amplitude_rad_per_s").number();
  seg.vibration_frequency_hz = node.at("vibration_frequency_hz").number();
  for (const auto& p : node.at("expected_adev").items())
    seg.expected_adev.push_back(ExpectedAdev{.tau_s = p.at("tau_s").number(),
                                             .m = p.at("m").integer(),
                                             .adev = p.at("adev_rad_per_s").number(),
                                             .quantizer_bound = p.has("quantizer_bound_rel")
                                                                    ? p.at("quantizer_bound_rel").number()
                                                                    : 0.0});
  return seg;
}

AxisTruth read_axis(const JsonNode& node) {
  AxisTruth axis;
  axis.name = node.at("name").string();
  axis.bias = node.at("bias_rad_per_s").number();
  if (node.has("quantizer_step_rad")) axis.quantizer_step = node.at("quantizer_step_rad").number();
  for (const auto& seg : node.at("segments").items()) axis.segments.push_back(read_segment(seg));
  return axis;
}

TruthBurst read_burst(const JsonNode& node) {
  TruthBurst b;
  b.start_s = node.at("start_s").number();
  b.end_s = node.at("end_s").number();
  b.frequency_hz = node.at("frequency_hz").number();
  b.amplitude = node.at("amplitude_rad_per_s").number();
  b.ramp_s = node.at("ramp_s").number();
  b.axes = node.at("axes").strings();
  return b;
}

RecordFiles read_record(const JsonNode& node) {
  RecordFiles r;
  r.format = node.at("format").string();
  r.unit = node.at("unit").string();
  for (const auto& f : node.at("files").items()) {
    RecordFiles::File file{f.at("axis").string(), f.at("path").string(), f.at("column").string()};
    if (f.has("size_bytes")) file.size_bytes = f.at("size_bytes").unsigned_integer();
    if (f.has("crc32")) {
      const JsonNode crc = f.at("crc32");
      try {
        file.crc32 = parse_crc32(crc.string());
      } catch (const std::invalid_argument&) {
        crc.fail("expected 8 lowercase hexadecimal digits");
      }
    }
    r.files.push_back(file);
  }
  return r;
}

long line_of_byte(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte, text.size());
  return 1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<long>(end), '\n'));
}

}  // namespace

std::string truth_to_json(const Truth& truth, const RecordFiles* record) {
  json axes = json::array();
  for (const auto& a : truth.axes) axes.push_back(axis_json(a));
  json bursts = json::array();
  for (const auto& b : truth.bursts) bursts.push_back(burst_json(b));
  json out{{"format", std::string(kTruthFormat)},
           {"format_version", kTruthFormatVersion},
           {"scenario_name", truth.scenario_name},
           {"generator_version", truth.generator_version},
           {"seed", truth.seed},
           {"sample_rate_hz", truth.sample_rate_hz},
           {"duration_s", truth.duration_s},
           {"flicker_method", truth.flicker_method},
           {"axis_correlation", truth.axis_correlation},
           {"axes", axes},
           {"bursts", bursts}};
  if (record) out["record"] = record_json(*record);
  require_finite(out);
  return out.dump(2) + "\n";
}

TruthFile truth_from_json(std::string_view json_text, const std::string& source) {
  json root;
  try {
    root = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    throw InputError(std::string("JSON syntax error: ") + e.what(),
                     {.source = source, .line = line_of_byte(json_text, e.byte)});
  }
  const JsonNode top(root, "", source);
  if (top.at("format").string() != kTruthFormat)
    top.at("format").fail("not a gyronoise truth file; expected \"" + std::string(kTruthFormat) + "\"");
  if (top.at("format_version").integer() != kTruthFormatVersion)
    top.at("format_version").fail("unsupported truth format version; this build reads version " +
                                  std::to_string(kTruthFormatVersion));
  TruthFile file;
  Truth& t = file.truth;
  t.scenario_name = top.at("scenario_name").string();
  t.generator_version = top.at("generator_version").string();
  t.seed = top.at("seed").unsigned_integer();
  t.sample_rate_hz = top.at("sample_rate_hz").number();
  t.duration_s = top.at("duration_s").number();
  t.flicker_method = top.at("flicker_method").string();
  t.axis_correlation = top.at("axis_correlation").number();
  for (const auto& a : top.at("axes").items()) t.axes.push_back(read_axis(a));
  for (const auto& b : top.at("bursts").items()) t.bursts.push_back(read_burst(b));
  if (top.has("record")) file.record = read_record(top.at("record"));
  return file;
}

void write_truth_json(const std::filesystem::path& path, const Truth& truth,
                      const RecordFiles* record) {
  write_file_atomically(path, truth_to_json(truth, record));
}

TruthFile read_truth_json(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot open the truth file", {.source = path.string()});
  std::ostringstream text;
  text << in.rdbuf();
  return truth_from_json(text.str(), path.string());
}

}  // namespace gyronoise::io
