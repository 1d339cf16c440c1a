#pragma once
// What an output path is, decided in ONE place for every output of the tool (--out,
// -o, --kalibr, --plot, simulate's data and truth files, validate's results.json and
// report.md):
//  * a regular file or a path that does not exist -> replace: written to a temporary in
//    the same directory and renamed over it (io::AtomicFile), so it is never half-written;
//  * a symlink -> followed to its final target, which is classified in turn (a link to a
//    regular file is replaced THERE; the link itself stays a link);
//  * "-", a FIFO or a character device (/dev/null, /dev/tty) -> stream: opened write-only
//    and written in place, never renamed over (as root, renaming over /dev/null would
//    break the system);
//  * an inherited descriptor named as a path (/dev/stdout, /dev/stderr, /dev/fd/N,
//    /proc/self/fd/N) -> stream through that descriptor, whatever it refers to, so that
//    the shell's redirection keeps its offset and O_APPEND (`-o /dev/stdout >> log`
//    appends; following the link would replace the log). /dev/stdout is "-".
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
  int descriptor = -1;              ///< an inherited descriptor other than 1 (/dev/fd/N), else -1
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

/// The same check for the files of one run directory (simulate's data and truth,
/// validate's results and report): there only the directory's content can make two
/// of them one file (a symlink), so it is an InputError naming the directory (exit 1).
void check_distinct_run_files(const std::vector<std::pair<std::string, std::string>>& files);

/// An output directory (simulate --out, validate --out): if `dir` exists it must be a
/// directory (or a symlink to one); otherwise InputError naming it and what it is.
void check_output_directory(const std::filesystem::path& dir);

/// "a directory", "a socket", "a FIFO", ... for the file type in st_mode.
std::string describe_file_type(unsigned mode);

}  // namespace gyronoise::io
