#pragma once
// The JSON form of a bag's stamps (io/bag_stamps.hpp), shared by the allan and davar
// writers (internal):
//   "stamps": { "messages", "rate_hz", "median_step_s", "jitter", "max_jitter",
//               "receive_time_fallback": true|false (header stamps all zero: record times used),
//               "gaps": [ { "after_index", "time_s", "step_s" } ], "stretches",
//               "analysed": { "first", "count", "start_s", "sample_interval_s" } }
// jitter and max_jitter are fractions of the median step.
#include <nlohmann/json.hpp>

#include "gyronoise/io/bag_stamps.hpp"

namespace gyronoise::io::detail {

inline nlohmann::ordered_json stamps_json(const StampReport& s) {
  nlohmann::ordered_json j;
  j["messages"] = s.messages;
  j["rate_hz"] = s.rate_hz;
  j["median_step_s"] = s.median_step_s;
  j["jitter"] = s.jitter;
  j["max_jitter"] = s.max_jitter;
  j["receive_time_fallback"] = s.fell_back_to_receive_time;
  j["gaps"] = nlohmann::ordered_json::array();
  for (const auto& g : s.gaps) j["gaps"].push_back({{"after_index", g.after_index}, {"time_s", g.time_s}, {"step_s", g.step_s}});
  j["stretches"] = s.stretches;
  j["analysed"] = {{"first", s.first}, {"count", s.count}, {"start_s", s.start_s},
                   {"sample_interval_s", s.sample_interval_s}};
  return j;
}

}  // namespace gyronoise::io::detail
