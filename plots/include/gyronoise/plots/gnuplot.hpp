#pragma once
// A small shared helper to draw ONE image file with gnuplot, through gnuplot-iostream.
//
// Usage (every plot of the project follows this pattern):
//
//   plots::GnuplotImage image("out/allan.png");          // .png -> pngcairo, .svg -> svg
//   image.script() << "set logscale xy\n"
//                  << "plot '-' using 1:2 with lines title " << plots::quote("x") << "\n";
//   image.send_rows({{1.0, 2.0}, {2.0, 3.0}});            // one inline data block per '-'
//   image.commit();                                       // wait for gnuplot, deliver the picture
//
// * The terminal (pngcairo or svg, enhanced text, UTF-8) and the output are already set
//   when script() is first used; write only the plot's own commands.
// * gnuplot draws into a private scratch directory; commit() delivers the picture
//   through io::AtomicFile (the output rule of io/output_target.hpp: a regular file is
//   replaced atomically, a FIFO or device written as a stream, a directory refused,
//   checked when the image is created). A failed or interrupted plot never leaves a
//   partial file; the destructor and the interrupt handlers remove the temporaries.
// * gnuplot's exit status and standard error are captured: a missing gnuplot, a
//   script error or an empty picture throws InputError naming the output file and
//   quoting gnuplot's own message.
// * While an image is open SIGPIPE is ignored (restored afterwards), so a gnuplot that
//   dies early turns into an error rather than killing the process. Not thread-safe:
//   draw one image at a time.
// * User-supplied text (file or column names, units) should be passed through quote()
//   and marked `noenhanced`, so that '_' or '^' are not read as sub/superscripts.
#include <filesystem>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "gyronoise/core/units.hpp"

namespace gyronoise::plots {

enum class ImageFormat { png, svg };

/// png for a ".png" name (pngcairo terminal), svg for ".svg" (case-insensitive);
/// anything else throws InputError naming the path.
ImageFormat image_format(const std::filesystem::path& path);

struct GnuplotOptions {
  int width_px = 900;              ///< picture width, pixels (svg: user units), in [100, 10000]
  int height_px = 600;             ///< picture height, pixels, in [100, 10000]
  std::string font = "sans,11";    ///< gnuplot font spec "name,size"
  /// gnuplot executable. Empty: $GYRONOISE_GNUPLOT when set, else "gnuplot" from PATH.
  std::string program;
  /// Throws InputError naming the field and the value when out of range.
  void validate() const;
};

/// One gnuplot process drawing one image file (see the file comment).
class GnuplotImage {
 public:
  /// Starts gnuplot with the terminal chosen by the extension of `output`.
  /// Throws InputError for an unsupported extension or if no process can be started.
  explicit GnuplotImage(std::filesystem::path output, GnuplotOptions options = {});
  GnuplotImage(const GnuplotImage&) = delete;
  GnuplotImage& operator=(const GnuplotImage&) = delete;
  ~GnuplotImage();

  /// The command stream to gnuplot (full-precision scientific formatting).
  std::ostream& script();
  /// Sends one inline data block (for one "'-'" of a plot command): one row per inner
  /// vector, columns separated by blanks, terminated by "e".
  void send_rows(const std::vector<std::vector<double>>& rows);
  /// Writes the rows into a data file of the private scratch directory (an empty row is
  /// a blank line: a break between lines, or between the scans of a pm3d surface) and
  /// returns its gnuplot-quoted name, to stand for "'-'" in a plot command. gnuplot
  /// reads a file some ten times faster than inline data from its pipe (one byte per
  /// read() there): for pictures of 10^4 rows and more. Removed with the scratch directory.
  std::string data_file(const std::vector<std::vector<double>>& rows);
  /// Ends the script and waits for gnuplot; throws InputError with gnuplot's message if
  /// it is missing, failed, or drew nothing. The picture is then in the temporary.
  void finish();
  /// finish() if not done yet, then delivers the picture to the output path.
  void commit();

  const std::filesystem::path& path() const;
  ImageFormat format() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A gnuplot double-quoted string literal of `text` (backslash and quote escaped).
std::string quote(std::string_view text);

/// The axes every deviation-against-tau picture shares: log-log with decade labels,
/// tau in s on x, `y_label` (quoted here) on y, major and minor grid.
void write_tau_axes(std::ostream& gp, std::string_view y_label);

/// The rate unit the deviation axis of every picture (Allan and fit) is in unless the
/// caller chooses another: the coefficients' conventional deg/h (B's unit,
/// core/coefficients.hpp), what gyro data sheets are read in.
const units::Unit& default_deviation_unit();

}  // namespace gyronoise::plots
