#include "gyronoise/plots/gnuplot.hpp"

#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include <gnuplot-iostream.h>

#include "gyronoise/core/coefficients.hpp"
#include "gyronoise/core/error.hpp"
#include "gyronoise/io/atomic_file.hpp"
#include "gyronoise/io/output_cleanup.hpp"
#include "gyronoise/core/text.hpp"

namespace gyronoise::plots {
namespace {

// POSIX shell single-quoting: 'it'\''s'.
std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string gnuplot_program(const GnuplotOptions& options) {
  if (!options.program.empty()) return options.program;
  if (const char* env = std::getenv("GYRONOISE_GNUPLOT"); env && *env) return env;
  return "gnuplot";
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The last few lines of gnuplot's standard error, for the error message.
std::string stderr_excerpt(const std::string& text) {
  constexpr std::size_t kMax = 600;
  std::string trimmed = text;
  while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.back()))) trimmed.pop_back();
  if (trimmed.size() > kMax) trimmed = "..." + trimmed.substr(trimmed.size() - kMax);
  return trimmed;
}

// A private scratch directory for gnuplot's standard error and exit status.
std::filesystem::path make_scratch_dir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "gyronoise-gnuplot-XXXXXX").string();
  if (!::mkdtemp(pattern.data()))
    throw InputError("cannot create a temporary directory for gnuplot",
                     {.source = std::filesystem::temp_directory_path().string()});
  return pattern;
}

std::string terminal_command(ImageFormat format, const GnuplotOptions& o) {
  std::ostringstream cmd;
  cmd << "set encoding utf8\n";
  if (format == ImageFormat::png)
    cmd << "set terminal pngcairo enhanced color size " << o.width_px << "," << o.height_px
        << " font " << quote(o.font) << "\n";
  else
    cmd << "set terminal svg enhanced size " << o.width_px << "," << o.height_px << " font "
        << quote(o.font) << " background rgb 'white'\n";
  return cmd.str();
}

}  // namespace

ImageFormat image_format(const std::filesystem::path& path) {
  const std::string ext = text::lower(path.extension().string());
  if (ext == ".png") return ImageFormat::png;
  if (ext == ".svg") return ImageFormat::svg;
  throw InputError("unsupported picture type: the name must end in .png or .svg",
                   {.source = path.string()});
}

void GnuplotOptions::validate() const {
  if (width_px < 100 || width_px > 10000)
    throw InputError("picture width must be in [100, 10000] pixels",
                     {.key = "width_px", .value = std::to_string(width_px)});
  if (height_px < 100 || height_px > 10000)
    throw InputError("picture height must be in [100, 10000] pixels",
                     {.key = "height_px", .value = std::to_string(height_px)});
}

void write_tau_axes(std::ostream& gp, std::string_view y_label) {
  gp << "set logscale xy 10\n"
        "set format x '10^{%L}'\n"
        "set format y '10^{%L}'\n"
        "set xlabel 'averaging time τ [s]'\n"
        "set ylabel "
     << quote(y_label) << " noenhanced\n"
     << "set grid xtics ytics mxtics mytics lt 1 lw 1 lc rgb '#c8c8c8', lt 1 lw 1 lc rgb '#ececec'\n";
}

const units::Unit& default_deviation_unit() {
  return units::find_unit(conventional_unit_symbol(NoiseTerm::B), units::Dimension::rate);
}

std::string quote(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '\\' || c == '"') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

struct GnuplotImage::Impl {
  std::filesystem::path output;
  // gnuplot draws into `temporary` inside the private scratch directory; commit()
  // delivers it through io::AtomicFile, so a picture reaches a FIFO, a device, a
  // symlink's target or a regular file by the same rule as every other output.
  std::filesystem::path temporary;
  std::filesystem::path scratch;
  std::unique_ptr<io::AtomicFile> destination;
  std::vector<io::TemporaryRegistration> registrations;  // removed on SIGINT/SIGTERM too
  ImageFormat format = ImageFormat::png;
  std::string program;
  std::unique_ptr<Gnuplot> gp;
  struct sigaction old_sigpipe {};
  bool sigpipe_saved = false;
  bool finished = false;
  bool failed = false;
  bool committed = false;
  int data_files = 0;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  // Runs also when the GnuplotImage constructor throws half-way.
  ~Impl() {
    try {
      close_pipe();
    } catch (...) {  // a destructor must not throw; the error was or will be reported
    }
    restore_sigpipe();
    std::error_code ec;
    if (!scratch.empty()) std::filesystem::remove_all(scratch, ec);
  }

  void register_scratch() {
    registrations.emplace_back(scratch);
    for (const char* name : {"stderr", "status"}) registrations.emplace_back(scratch / name);
    registrations.emplace_back(temporary);
  }

  // Copies the drawn picture to its destination and commits it there.
  void deliver() {
    std::ifstream in(temporary, std::ios::binary);
    if (!in) fail("cannot read the picture gnuplot drew");
    destination->stream() << in.rdbuf();
    destination->commit();
  }

  void ignore_sigpipe() {
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    sigpipe_saved = ::sigaction(SIGPIPE, &ignore, &old_sigpipe) == 0;
  }

  void restore_sigpipe() {
    if (sigpipe_saved) ::sigaction(SIGPIPE, &old_sigpipe, nullptr);
    sigpipe_saved = false;
  }

  // Closing the pipe makes gnuplot read EOF and exit; the wrapper shell then records
  // its status. gnuplot-iostream's destructor does pclose(), which waits for the shell.
  void close_pipe() {
    if (!gp) return;
    *gp << "set output\n";
    gp.reset();
  }

  int exit_status() const {
    std::ifstream in(scratch / "status");
    int status = -1;
    if (!(in >> status)) return -1;
    return status;
  }

  [[noreturn]] void fail(const std::string& rule) const {
    throw InputError(rule, {.source = output.string()});
  }

  void check_result() const {
    const int status = exit_status();
    const std::string errors = stderr_excerpt(read_text_file(scratch / "stderr"));
    if (status == 127)
      fail("gnuplot not found (looked for '" + program +
           "'): install it (Debian: apt-get install gnuplot-nox), or name it in $GYRONOISE_GNUPLOT");
    if (status == 126) fail("gnuplot '" + program + "' cannot be executed: " + errors);
    if (status != 0)
      fail("gnuplot failed (exit status " + std::to_string(status) + ")" +
           (errors.empty() ? std::string() : ": " + errors));
    std::error_code ec;
    const auto size = std::filesystem::file_size(temporary, ec);
    if (ec || size == 0)
      fail("gnuplot drew nothing" + (errors.empty() ? std::string() : ": " + errors));
  }
};

GnuplotImage::GnuplotImage(std::filesystem::path output, GnuplotOptions options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->output = std::move(output);
  impl_->format = image_format(impl_->output);
  impl_->destination = std::make_unique<io::AtomicFile>(impl_->output, /*binary=*/true);
  impl_->program = gnuplot_program(options);
  impl_->scratch = make_scratch_dir();
  impl_->temporary = impl_->scratch / (impl_->format == ImageFormat::png ? "picture.png" : "picture.svg");
  impl_->register_scratch();
  // The shell wrapper keeps gnuplot's stderr and exit status, which popen() would lose.
  const std::string command = shell_quote(impl_->program) + " 2>" +
                              shell_quote((impl_->scratch / "stderr").string()) + " >/dev/null; echo $? >" +
                              shell_quote((impl_->scratch / "status").string());
  impl_->ignore_sigpipe();
  try {
    impl_->gp = std::make_unique<Gnuplot>(command);
  } catch (const std::exception& e) {
    impl_->restore_sigpipe();
    throw InputError(std::string("cannot start gnuplot: ") + e.what(), {.source = impl_->output.string()});
  }
  *impl_->gp << terminal_command(impl_->format, options)
             << "set output " << quote(impl_->temporary.string()) << "\n";
}

GnuplotImage::~GnuplotImage() = default;

std::ostream& GnuplotImage::script() {
  GYRONOISE_EXPECTS(impl_->gp != nullptr);
  return *impl_->gp;
}

void GnuplotImage::send_rows(const std::vector<std::vector<double>>& rows) {
  GYRONOISE_EXPECTS(impl_->gp != nullptr);
  impl_->gp->send1d(rows);
}

std::string GnuplotImage::data_file(const std::vector<std::vector<double>>& rows) {
  GYRONOISE_EXPECTS(impl_->gp != nullptr);
  const std::filesystem::path path = impl_->scratch / ("data-" + std::to_string(++impl_->data_files) + ".dat");
  impl_->registrations.emplace_back(path);
  std::string text;
  text.reserve(rows.size() * 64);
  char cell[32];
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) text += ' ';
      const auto done = std::to_chars(cell, cell + sizeof cell, row[i]);  // shortest round trip
      text.append(cell, done.ptr);
    }
    text += '\n';
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) impl_->fail("cannot write gnuplot's data file " + path.string());
  return quote(path.string());
}

void GnuplotImage::finish() {
  if (impl_->failed) impl_->fail("gnuplot failed earlier; the picture was not drawn");
  if (impl_->finished) return;
  impl_->close_pipe();
  impl_->restore_sigpipe();
  impl_->failed = true;  // until check_result() has passed
  impl_->check_result();
  impl_->failed = false;
  impl_->finished = true;
}

void GnuplotImage::commit() {
  finish();
  impl_->deliver();
  impl_->committed = true;
}

const std::filesystem::path& GnuplotImage::path() const { return impl_->output; }
ImageFormat GnuplotImage::format() const { return impl_->format; }

}  // namespace gyronoise::plots
