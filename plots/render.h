// Drawing a figure: its data (CSV) and gnuplot script are written beside the
// image, and gnuplot renders the image. Every file is written to a temporary
// name in the output folder and renamed once complete, so an error leaves no
// partial file behind.
#pragma once

#include <string>

namespace m3po::plots {

// What a plot function produces: everything needed to draw it, no pixels.
struct Figure {
  // The drawn data: a CSV file with a header row; gnuplot blocks are
  // separated by blank lines (docs/plots.md).
  std::string data;
  // gnuplot commands that draw the data. They read the data from the gnuplot
  // variable `datafile` and run after RenderHeader (terminal, output,
  // separator).
  std::string script;
};

enum class ImageFormat { kPng, kSvg };

// From the image path's extension: ".png" or ".svg"; throws
// std::invalid_argument naming the path otherwise.
ImageFormat FormatOf(const std::string& image_path);

struct RenderSettings {
  std::string gnuplot = "gnuplot";  // Executable: a name looked up on PATH, or a path.
  int width = 800;                  // Image size in pixels, in [100, 10000].
  int height = 600;

  // Throws std::invalid_argument naming the parameter and its range.
  void Validate() const;
};

// The script's first lines: the terminal (pngcairo or svg at the settings'
// size) and defaults for `datafile` and `outfile` (the final file names, no
// folder), so that `gnuplot NAME.gp` run in the output folder redraws NAME.png
// from NAME.csv.
std::string RenderHeader(ImageFormat format, const RenderSettings& settings,
                         const std::string& data_name, const std::string& image_name);

// The files Render wrote.
struct Rendered {
  std::string image;     // FOLDER/NAME of the path given ("./NAME" when it had no folder).
  std::string data;      // The image path with extension ".csv".
  std::string script;    // The image path with extension ".gp".
  std::string messages;  // Whatever gnuplot printed (warnings); empty when clean.
};

// Full path of the gnuplot executable, or "" when it cannot be found.
std::string FindExecutable(const std::string& name);

// What Render checks before writing anything: the settings, the extension, that
// the output folder exists and that gnuplot can be found (its full path is
// returned). Commands call it before their work, so a bad --out fails first.
std::string CheckRenderTarget(const std::string& image_path, const RenderSettings& settings);

// Writes fig's data and script beside image_path and runs gnuplot to draw the
// image. Throws std::runtime_error, leaving none of the three files created or
// changed, when the output folder does not exist or is not writable, gnuplot
// cannot be found, or gnuplot fails (its messages included); throws
// std::invalid_argument for bad settings or an unknown extension.
Rendered Render(const Figure& fig, const std::string& image_path, const RenderSettings& settings);

}  // namespace m3po::plots
