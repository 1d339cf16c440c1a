// gyronoise: simulate gyro records with known truth, analyse them, score estimators.
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <new>
#include <vector>

#include "command.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"
#include "gyronoise/io/output_cleanup.hpp"
#include "gyronoise/io/output_stream.hpp"
#include "option_checks.hpp"

namespace gyronoise::cli {
namespace {
std::vector<CommandSpec>& registry() {
  static std::vector<CommandSpec> specs;
  return specs;
}

/// The reader of an output went away (`gyronoise allan d.csv | head -1`): stop quietly,
/// as the conventional SIGPIPE death (status 141), temporaries already removed by the
/// unwinding (and by the handler, had the signal itself arrived).
[[noreturn]] void quiet_stop_on_broken_pipe() {
  io::remove_registered_temporaries();
  ::signal(SIGPIPE, SIG_DFL);
  ::raise(SIGPIPE);
  std::_Exit(128 + SIGPIPE);  // SIGPIPE blocked by the parent: the same status by hand
}

/// What is still buffered for standard output goes out before an error message.
void flush_standard_output_quietly() {
  try {
    io::finish_standard_output();
  } catch (const std::exception&) {  // the error being reported matters more
  }
}

/// CLI11's parse errors in the tool's own form: the prefix of every usage error, and
/// cut to a readable length (CLI11 quotes unexpected arguments whole).
std::string usage_failure(const CLI::App*, const CLI::Error& e) {
  constexpr std::size_t kMaxMessageChars = 400;
  return "gyronoise: usage error: " + shown(e.what(), kMaxMessageChars) + "\nRun with --help for more information.\n";
}
}  // namespace

Registrar::Registrar(CommandSpec spec) { registry().push_back(std::move(spec)); }

int finish_output(int status) {
  try {
    io::finish_standard_output();
  } catch (const io::OutputError& e) {
    if (e.errno_value() == EPIPE) quiet_stop_on_broken_pipe();
    std::cerr << "gyronoise: error: " << e.what() << "\n";
    return status == 0 ? 1 : status;
  }
  return status;
}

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
      if (sub->parsed()) {
        const int status = action();
        io::finish_standard_output();  // every write to stdout checked, too
        return status;
      }
  } catch (const io::OutputError& e) {
    if (e.errno_value() == EPIPE) quiet_stop_on_broken_pipe();
    flush_standard_output_quietly();
    std::cerr << "gyronoise: error: " << e.what() << "\n";
    return 1;
  } catch (const InputError& e) {
    flush_standard_output_quietly();
    std::cerr << "gyronoise: error: " << e.what() << "\n";
    return 1;
  } catch (const UsageError& e) {
    flush_standard_output_quietly();
    std::cerr << "gyronoise: usage error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    // Memory the checks up front could not foresee (another process took it, or a limit
    // below what MemAvailable shows): the environment, not a defect.
    flush_standard_output_quietly();
    std::cerr << "gyronoise: error: not enough memory for this run (std::bad_alloc); free memory, raise the "
                 "limit (ulimit -v) or give a shorter record\n";
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // The file system refused something (a removed working directory, a permission):
    // the environment as well.
    flush_standard_output_quietly();
    std::cerr << "gyronoise: error: " << text::shown(e.what(), 400) << "\n";
    return 1;
  } catch (const std::exception& e) {
    flush_standard_output_quietly();
    // A broken internal precondition: never a crash, but not the user's fault either,
    // so a code of its own.
    std::cerr << "gyronoise: internal error: " << e.what() << "\n";
    return 3;
  }
  return 2;
}

}  // namespace gyronoise::cli

int main(int argc, char** argv) {
  // Temporaries go on Ctrl-C, SIGTERM, SIGHUP and SIGPIPE; stdout writes are checked.
  gyronoise::io::install_interrupt_cleanup();
  gyronoise::io::use_checked_standard_output();
  return gyronoise::cli::finish_output(gyronoise::cli::run(argc, argv));
}
