#pragma once
// What an output path is, decided in ONE place for every output of the tool (--out,
// -o, --kalibr, --plot, simulate's data and truth files, validate's results.json and
// report.md):
//  * a regular file or a path that does not exist -> replace: written to a temporary in
//    the same directory and renamed over it (io::AtomicFile), so it is never half-written;
//  * a symlink -> followed to its final target, which is classified in turn (a link to a
//    regular file is replaced THERE; the link itself stays a link);
//  * "-", a FIFO or a character device (/dev/null, /dev/stdout, /dev/tty,
//    /proc/self/fd/N of a pipe) -> stream: opened write-only and written in place, never
//    renamed over (as root, renaming over /dev/null would break the system);
//  * a directory, socket, block device or anything else -> refused: InputError naming
//    the path and what it is (exit 1).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace gyronoise::io {

enum class OutputKind { replace, stream };

struct OutputTarget {
  std::filesystem::path requested;  ///< as the user wrote it
  std::filesystem::path path;       ///< where the bytes go (symlinks followed); "-" for stdout
  OutputKind kind = OutputKind::replace;
  bool is_standard_output() const { return path == "-"; }
};

/// Classifies `path` as above; throws InputError for a refused kind or an unusable path.
OutputTarget resolve_output_target(const std::filesystem::path& path);

/// The same, only for the check up front (before any work); returns nothing.
void check_output_target(const std::filesystem::path& path);

/// Refuses (UsageError, exit 2) two outputs of one command that name the same file,
/// also through a symlink, "./X" or a hard link: each pair is (option, path). Empty
/// paths are skipped; two character devices (e.g. /dev/null twice) are allowed.
void check_distinct_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);

/// An output directory (simulate --out, validate --out): if `dir` exists it must be a
/// directory (or a symlink to one); otherwise InputError naming it and what it is.
void check_output_directory(const std::filesystem::path& dir);

/// "a directory", "a socket", "a FIFO", ... for the file type in st_mode.
std::string describe_file_type(unsigned mode);

}  // namespace gyronoise::io
