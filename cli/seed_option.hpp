#pragma once
// The --seed option of simulate and validate: the same rule as the scenario's `seed`
// key (io::parse_seed), checked on the text as typed, before CLI11 converts it (which
// would wrap -1 and saturate 2^64 to 2^64 - 1). A bad seed is a usage error (exit 2).
#include <string>

#include <CLI/CLI.hpp>

#include "gyronoise/io/scenario_yaml.hpp"

namespace gyronoise::cli {

inline CLI::Validator seed_rule() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (io::parse_seed(text)) return {};
        const std::string quoted = text.size() > 80 ? text.substr(0, 77) + "..." : text;
        return "value '" + quoted + "': " + std::string(io::kSeedRule) + " (the rule of the scenario's seed key)";
      },
      "SEED", "seed");
}

}  // namespace gyronoise::cli
