#pragma once
// A bag's result of several axes as one document (docs/bags.md, "Outputs of several
// axes"; internal): the form the allan, davar and changes writers share, each giving
// its single-record text or JSON per axis.
//   table: "# gyronoise COMMAND: SOURCE (FORMAT bag), topic TOPIC", "# stamps: ...", then
//          each axis's single-record table under "# ==== axis gx";
//   csv:   the single-record CSV with a first column `axis` (one header for all axes);
//   json:  { "source", "format", "topic", "stamps": {...} (bag_stamps_json.hpp),
//            "axes": [ { "axis", "topic", <the single-record document's keys> } ] }.
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "bag_stamps_json.hpp"
#include "gyronoise/io/bag_stamps.hpp"

namespace gyronoise::io::detail {

/// What names a bag in its document (the same for every axis).
struct BagHeading {
  const std::string& source;
  const std::string& format;
  const std::string& topic;
  const StampReport& stamps;
};

/// One axis's single-record output (text, or a JSON object).
template <class Output>
struct AxisOutput {
  std::string axis;
  Output output;
};

inline std::string bag_table(std::string_view command, const BagHeading& bag,
                             const std::vector<AxisOutput<std::string>>& axes) {
  std::string out = "# gyronoise " + std::string(command) + ": " + bag.source + " (" + bag.format + " bag), topic " +
                    bag.topic + "\n";
  out += "# stamps: " + bag.stamps.summary() + "\n";
  for (const auto& a : axes) out += "\n# ==== axis " + a.axis + "\n" + a.output;
  return out;
}

/// The rows of each axis's CSV after its header line, prefixed with the axis. The
/// headers must agree (they name the units): `refuse(k)` gives the InputError thrown
/// when axis k's differs from the first's.
template <class Refuse>
std::string bag_csv(const std::vector<AxisOutput<std::string>>& axes, Refuse&& refuse) {
  std::string out;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const std::string& rows = axes[k].output;
    std::size_t begin = rows.find('\n') + 1;
    const std::string header = "axis," + rows.substr(0, begin);
    if (out.empty()) out = header;
    if (!out.starts_with(header)) throw refuse(k);
    for (; begin < rows.size();) {
      const std::size_t end = rows.find('\n', begin);
      out += axes[k].axis + "," + rows.substr(begin, end - begin + 1);
      begin = end + 1;
    }
  }
  return out;
}

inline nlohmann::ordered_json bag_json(const BagHeading& bag,
                                       const std::vector<AxisOutput<nlohmann::ordered_json>>& axes) {
  nlohmann::ordered_json root;
  root["source"] = bag.source;
  root["format"] = bag.format;
  root["topic"] = bag.topic;
  root["stamps"] = stamps_json(bag.stamps);
  root["axes"] = nlohmann::ordered_json::array();
  for (const auto& a : axes) {
    nlohmann::ordered_json entry;
    entry["axis"] = a.axis;
    entry["topic"] = bag.topic;
    for (auto it = a.output.begin(); it != a.output.end(); ++it) entry[it.key()] = it.value();
    root["axes"].push_back(std::move(entry));
  }
  return root;
}

}  // namespace gyronoise::io::detail
