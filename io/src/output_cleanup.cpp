#include "gyronoise/io/output_cleanup.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

namespace gyronoise::io {
namespace {

constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
constexpr const char* kTemporaryMark = ".gyronoise-tmp.";

// A slot is published (in_use = true) only after its path is complete, and withdrawn
// before it is reused, so a handler interrupting the owner sees a whole path or none.
struct Slot {
  std::atomic<bool> in_use{false};
  std::atomic<bool> claimed{false};
  std::array<char, kPathBytes> path{};
};
std::array<Slot, kSlots> g_slots;

void remove_path(const char* path) noexcept {
  if (::unlink(path) != 0 && (errno == EISDIR || errno == EPERM)) ::rmdir(path);
}

extern "C" void cleanup_and_reraise(int sig) {
  const int saved = errno;
  remove_registered_temporaries();
  errno = saved;
  // SA_RESETHAND restored the default action and SA_NODEFER left the signal unblocked.
  ::raise(sig);
}

/// ".<name>.gyronoise-tmp." (appended piece by piece: GCC 12's -Wrestrict misfires on
/// "." + std::string).
std::string temporary_prefix(const std::filesystem::path& target) {
  std::string prefix = ".";
  prefix += target.filename().string();
  prefix += kTemporaryMark;
  return prefix;
}

}  // namespace

TemporaryRegistration::TemporaryRegistration(const std::filesystem::path& path) {
  std::error_code ec;
  const std::string text = std::filesystem::absolute(path, ec).string();
  if (ec || text.size() >= kPathBytes) return;  // cannot be watched; still removed by its owner
  for (std::size_t i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (!g_slots[i].claimed.compare_exchange_strong(expected, true)) continue;
    std::memcpy(g_slots[i].path.data(), text.c_str(), text.size() + 1);
    g_slots[i].in_use.store(true);
    slot_ = static_cast<int>(i);
    return;
  }
  // All slots taken (never in this tool, which holds a handful): the owner still
  // removes the file on every path but an interrupt.
}

TemporaryRegistration::TemporaryRegistration(TemporaryRegistration&& other) noexcept : slot_(other.slot_) {
  other.slot_ = -1;
}

TemporaryRegistration& TemporaryRegistration::operator=(TemporaryRegistration&& other) noexcept {
  if (this != &other) {
    release();
    slot_ = other.slot_;
    other.slot_ = -1;
  }
  return *this;
}

TemporaryRegistration::~TemporaryRegistration() { release(); }

void TemporaryRegistration::release() noexcept {
  if (slot_ < 0) return;
  g_slots[static_cast<std::size_t>(slot_)].in_use.store(false);
  g_slots[static_cast<std::size_t>(slot_)].claimed.store(false);
  slot_ = -1;
}

void remove_registered_temporaries() noexcept {
  // Twice: a registered directory can only go once the files in it are gone.
  for (int pass = 0; pass < 2; ++pass)
    for (auto& slot : g_slots)
      if (slot.in_use.load()) remove_path(slot.path.data());
}

void install_interrupt_cleanup() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler == SIG_IGN) continue;
    struct sigaction action {};
    action.sa_handler = cleanup_and_reraise;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND | SA_NODEFER;
    ::sigaction(sig, &action, nullptr);
  }
}

std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  std::string name = temporary_prefix(target);
  name += std::to_string(::getpid());
  return target.parent_path() / name;
}

int remove_stale_temporaries(const std::filesystem::path& target) {
  const std::string prefix = temporary_prefix(target);
  const std::filesystem::path dir = target.parent_path().empty() ? "." : target.parent_path();
  std::error_code ec;
  int removed = 0;
  for (auto it = std::filesystem::directory_iterator(dir, ec); !ec && it != std::filesystem::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const long pid = std::stol(digits);
    if (pid == ::getpid() || pid <= 0) continue;
    // kill(pid, 0) fails with ESRCH only when no such process exists; EPERM means it runs.
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    struct stat st {};
    if (::lstat(it->path().c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (::unlink(it->path().c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace gyronoise::io
