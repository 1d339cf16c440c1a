// gyronoise: simulate gyro records with known truth, analyse them, score estimators.
#include <algorithm>
#include <iostream>
#include <vector>

#include "command.hpp"
#include "gyronoise/core/error.hpp"
#include "option_checks.hpp"

namespace gyronoise::cli {
namespace {
std::vector<CommandSpec>& registry() {
  static std::vector<CommandSpec> specs;
  return specs;
}
}  // namespace

Registrar::Registrar(CommandSpec spec) { registry().push_back(std::move(spec)); }

namespace {
/// CLI11's parse errors in the tool's own form: the prefix of every usage error, and
/// cut to a readable length (CLI11 quotes unexpected arguments whole).
std::string usage_failure(const CLI::App*, const CLI::Error& e) {
  constexpr std::size_t kMaxMessageChars = 400;
  return "gyronoise: usage error: " + shown(e.what(), kMaxMessageChars) + "\nRun with --help for more information.\n";
}
}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"gyronoise: gyroscope noise simulation, Allan analysis and estimator validation",
               "gyronoise"};
  app.require_subcommand(1);
  app.failure_message(usage_failure);
  app.set_version_flag("--version", std::string("gyronoise ") + GYRONOISE_VERSION_STRING);
  auto specs = registry();
  std::sort(specs.begin(), specs.end(),
            [](const CommandSpec& a, const CommandSpec& b) { return a.order < b.order; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (auto& spec : specs) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.description);
    actions.emplace_back(sub, spec.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    for (auto& [sub, action] : actions)
      if (sub->parsed()) return action();
  } catch (const InputError& e) {
    std::cerr << "gyronoise: error: " << e.what() << "\n";
    return 1;
  } catch (const UsageError& e) {
    std::cerr << "gyronoise: usage error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    // A broken internal precondition or resource exhaustion: never a crash, but not
    // the user's fault either, so a code of its own.
    std::cerr << "gyronoise: internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}

}  // namespace gyronoise::cli

int main(int argc, char** argv) { return gyronoise::cli::run(argc, argv); }
