#include "gyronoise/io/output_target.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>

#include "gyronoise/core/error.hpp"

namespace gyronoise::io {
namespace {

constexpr int kMaxSymlinkHops = 40;  // as the kernel's ELOOP limit

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& rule) {
  throw InputError(rule, {.source = path.string()});
}

std::optional<struct stat> lstat_of(const std::filesystem::path& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) return st;
  if (errno == ENOENT) return std::nullopt;
  refuse(path, std::string("cannot examine the output path: ") + std::strerror(errno));
}

/// Follows symlinks one hop at a time, so that a dangling link yields the path it
/// points to (which will be created) rather than the link (which would be replaced).
std::filesystem::path follow_links(const std::filesystem::path& requested) {
  std::filesystem::path p = requested;
  for (int hop = 0; hop < kMaxSymlinkHops; ++hop) {
    const auto st = lstat_of(p);
    if (!st || !S_ISLNK(st->st_mode)) return p;
    std::error_code ec;
    const std::filesystem::path target = std::filesystem::read_symlink(p, ec);
    if (ec) refuse(requested, "cannot read the symbolic link: " + ec.message());
    // /proc/self/fd/N of a pipe or socket reads "pipe:[123]": not a path. stat() follows
    // such magic links itself, so the link is kept and classified by stat below.
    if (target.is_relative() && p.parent_path().string().rfind("/proc/", 0) == 0) return p;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  refuse(requested, "too many levels of symbolic links");
}

/// stat() of the identity of an output (for duplicate detection).
struct Identity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  bool char_device = false;
  std::string canonical;
  bool operator==(const Identity& o) const {
    return exists == o.exists && (exists ? dev == o.dev && ino == o.ino : canonical == o.canonical);
  }
};

Identity identity_of(const std::string& path) {
  Identity id;
  if (path == "-") {
    id.canonical = "-";
    struct stat st {};
    if (::fstat(STDOUT_FILENO, &st) == 0) id = {true, st.st_dev, st.st_ino, S_ISCHR(st.st_mode), "-"};
    return id;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return {true, st.st_dev, st.st_ino, S_ISCHR(st.st_mode), path};
  std::error_code ec;
  // absolute() first: weakly_canonical leaves a relative path with no existing prefix as it is.
  id.canonical = std::filesystem::weakly_canonical(std::filesystem::absolute(follow_links(path)), ec).string();
  if (ec) id.canonical = std::filesystem::absolute(path).lexically_normal().string();
  return id;
}

}  // namespace

std::string describe_file_type(unsigned mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISREG(mode)) return "a regular file";
  return "not a regular file";
}

OutputTarget resolve_output_target(const std::filesystem::path& path) {
  if (path.empty()) refuse(path, "empty output path");
  if (path == "-") return {path, path, OutputKind::stream};
  const std::filesystem::path resolved = follow_links(path);
  struct stat st {};
  if (::stat(resolved.c_str(), &st) != 0) {
    if (errno == ENOENT) return {path, resolved, OutputKind::replace};  // created anew
    refuse(path, std::string("cannot examine the output path: ") + std::strerror(errno));
  }
  if (S_ISREG(st.st_mode)) return {path, resolved, OutputKind::replace};
  if (S_ISFIFO(st.st_mode) || S_ISCHR(st.st_mode)) return {path, resolved, OutputKind::stream};
  refuse(path, "is " + describe_file_type(st.st_mode) +
                   ": an output must be a regular file, a new name, a FIFO, a character device or '-'");
}

void check_output_target(const std::filesystem::path& path) { (void)resolve_output_target(path); }

void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].second.empty()) continue;
    const Identity a = identity_of(outputs[i].second);
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      if (outputs[j].second.empty()) continue;
      const Identity b = identity_of(outputs[j].second);
      if (a == b && !(a.char_device && b.char_device))
        throw UsageError(outputs[i].first + " '" + outputs[i].second + "' and " + outputs[j].first + " '" +
                         outputs[j].second + "' name the same file: give each output its own");
    }
  }
}

void check_output_directory(const std::filesystem::path& dir) {
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT) return;  // created by the writer
    refuse(dir, std::string("cannot examine the output directory: ") + std::strerror(errno));
  }
  if (!S_ISDIR(st.st_mode))
    refuse(dir, "is " + describe_file_type(st.st_mode) + ", not a directory: --out names a directory here");
}

}  // namespace gyronoise::io
