#include "gyronoise/io/output_target.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <charconv>
#include <cstring>
#include <optional>

#include "gyronoise/core/error.hpp"
#include "gyronoise/core/text.hpp"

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

/// The temporary of a replaced file is ".<name>.gyronoise-tmp.<pid>" in its directory
/// (output_cleanup.hpp): a name that leaves no room for that could never be committed,
/// so it is refused before the work rather than after it.
void check_name_length(const std::filesystem::path& path) {
  constexpr std::size_t kTemporaryExtra = std::string_view(".").size() + std::string_view(".gyronoise-tmp.").size() + 10;
  const std::size_t name_max = static_cast<std::size_t>(NAME_MAX);
  if (path.filename().string().size() + kTemporaryExtra > name_max)
    refuse(path, "the file name is longer than " + std::to_string(name_max - kTemporaryExtra) +
                     " bytes, which leaves no room for the name of its temporary");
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

/// The descriptor a path names when it is one of the process's own (/dev/stdout,
/// /dev/fd/N, /proc/self/fd/N), else nullopt. Decided on the name, before any link is
/// followed: following it would reach the file behind a redirection and replace it.
std::optional<int> inherited_descriptor(const std::filesystem::path& path) {
  const std::string p = path.lexically_normal().string();
  if (p == "/dev/stdout") return STDOUT_FILENO;
  if (p == "/dev/stderr") return STDERR_FILENO;
  for (const std::string_view prefix : {"/dev/fd/", "/proc/self/fd/", "/proc/thread-self/fd/"}) {
    if (p.rfind(prefix, 0) != 0) continue;
    const std::string_view digits = std::string_view(p).substr(prefix.size());
    int fd = -1;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), fd);
    if (ec == std::errc{} && end == digits.data() + digits.size() && !digits.empty()) return fd;
  }
  return std::nullopt;
}

OutputTarget inherited_target(const std::filesystem::path& path, int fd) {
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0) refuse(path, "names descriptor " + std::to_string(fd) + ", which is not open");
  if ((flags & O_ACCMODE) == O_RDONLY)
    refuse(path, "names descriptor " + std::to_string(fd) + ", which is open for reading only");
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) refuse(path, "names a descriptor of a directory");
  if (fd == STDOUT_FILENO) return {path, "-", OutputKind::stream};
  return {path, path, OutputKind::stream, fd};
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
  const std::filesystem::path absolute = std::filesystem::absolute(follow_links(path), ec);
  if (ec) refuse(path, "cannot make the output path absolute (was the working directory removed?): " + ec.message());
  id.canonical = std::filesystem::weakly_canonical(absolute, ec).string();
  if (ec) id.canonical = absolute.lexically_normal().string();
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
  if (const auto fd = inherited_descriptor(path)) return inherited_target(path, *fd);
  check_name_length(path);
  const std::filesystem::path resolved = follow_links(path);
  struct stat st {};
  if (::stat(resolved.c_str(), &st) != 0) {
    if (errno == ENOENT) return {path, resolved, OutputKind::replace};  // created anew
    refuse(path, std::string("cannot examine the output path: ") + std::strerror(errno));
  }
  if (S_ISREG(st.st_mode)) {
    // A file without any write permission is one its owner protected: a rename would
    // replace it regardless (and root's access() always says yes), so the mode bits decide.
    if ((st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0)
      refuse(path, (resolved == path ? std::string("is") : "links to '" + text::shown(resolved.string()) + "', which is") +
                       " write-protected (no write permission): remove the protection or choose another name");
    return {path, resolved, OutputKind::replace};
  }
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
        throw UsageError(outputs[i].first + " '" + text::shown(outputs[i].second) + "' and " + outputs[j].first +
                         " '" + text::shown(outputs[j].second) + "' name the same file: give each output its own");
    }
  }
}

void check_distinct_run_files(const std::vector<std::pair<std::string, std::string>>& files) {
  try {
    check_distinct_outputs(files);
  } catch (const UsageError& e) {
    const std::filesystem::path dir = files.empty() ? "" : std::filesystem::path(files.front().second).parent_path();
    throw InputError(std::string(e.what()) + " (a symbolic link in the directory?)", {.source = dir.string()});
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
