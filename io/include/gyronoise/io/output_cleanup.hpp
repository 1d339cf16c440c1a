#pragma once
// Temporaries never outlive an interrupted run.
//
// Every temporary file or directory the tool creates is registered here while it
// exists. install_interrupt_cleanup() (called once by the CLI's main) sets handlers for
// SIGINT, SIGTERM, SIGHUP and SIGPIPE that unlink every registered path, then re-raise
// the signal with its default action, so the exit status still says "killed by
// SIGINT" (130 in a shell) or "SIGPIPE" (141). The registry is a fixed array written
// before a path is published, so the handler only reads and calls unlink()/rmdir(),
// both async-signal-safe.
//
// SIGKILL cannot be caught: a temporary it leaves is recognisable by its name,
// ".<name>.gyronoise-tmp.<pid>", and remove_stale_temporaries() (run by every
// io::AtomicFile before it creates its own) deletes those whose pid no longer runs.
#include <filesystem>

namespace gyronoise::io {

/// Registers `path` (a file, or an empty directory once its files are gone) for removal
/// on SIGINT/SIGTERM/SIGHUP/SIGPIPE for as long as the object lives. It does not
/// remove anything itself: the owner removes or renames the path, then the object dies.
class TemporaryRegistration {
 public:
  TemporaryRegistration() = default;
  explicit TemporaryRegistration(const std::filesystem::path& path);
  TemporaryRegistration(TemporaryRegistration&& other) noexcept;
  TemporaryRegistration& operator=(TemporaryRegistration&& other) noexcept;
  TemporaryRegistration(const TemporaryRegistration&) = delete;
  TemporaryRegistration& operator=(const TemporaryRegistration&) = delete;
  ~TemporaryRegistration();
  /// Stops watching the path (after it was renamed into place or removed).
  void release() noexcept;

 private:
  int slot_ = -1;
};

/// Installs the signal handlers described above. Signals the parent set to be ignored
/// (nohup's SIGHUP, a background job's SIGINT, an ignored SIGPIPE) stay ignored.
void install_interrupt_cleanup();

/// Removes every registered path now (the handlers' work, callable from normal code).
void remove_registered_temporaries() noexcept;

/// The temporary beside `target`: "<dir>/.<name>.gyronoise-tmp.<pid>".
std::filesystem::path temporary_path_for(const std::filesystem::path& target);

/// Deletes regular files "<dir>/.<name>.gyronoise-tmp.<pid>" beside `target` whose pid
/// is not a running process (left by a SIGKILL). Returns how many were removed.
int remove_stale_temporaries(const std::filesystem::path& target);

}  // namespace gyronoise::io
