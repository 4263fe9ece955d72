// Figures drawn by gnuplot: the data files and the .gp script are written beside the images, so that a
// figure can be restyled and redrawn by hand (`gnuplot NAME.gp` in the figures directory).
#pragma once

#include <string>
#include <vector>

#include "sges/experiments/curves.h"

namespace sges::experiments {

/// One curve: a median line, optionally with its min-max band.
struct PlotSeries {
  std::string title;              ///< Legend entry.
  std::string color;              ///< "#rrggbb".
  std::vector<BandPoint> points;  ///< The data.
  bool band = true;               ///< Draw the min-max band.
  bool marks = false;             ///< Mark the data points (for sparse measurements).
};

/// One set of axes.
struct PlotPanel {
  std::string id;                          ///< Short name for the data files (empty: the panel's number).
  std::string title;                       ///< Panel title.
  std::string xlabel;                      ///< x-axis label.
  std::string ylabel;                      ///< y-axis label.
  bool log_y = false;                      ///< Logarithmic y axis.
  std::string yrange;                      ///< gnuplot y range such as "[0:1]" (empty: automatic).
  bool key = true;                         ///< Draw the legend on this panel.
  std::string key_position = "top right";  ///< gnuplot key placement.
  std::vector<PlotSeries> series;          ///< The curves.
};

/// A figure of one or more panels on a grid, written as NAME.png and NAME.svg.
struct Figure {
  std::string name;               ///< File stem.
  int rows = 1;                   ///< Panel rows.
  int cols = 1;                   ///< Panel columns.
  int width = 800;                ///< Pixels.
  int height = 560;               ///< Pixels.
  std::vector<PlotPanel> panels;  ///< Row by row.
};

/// Writes dir/data/NAME[_<panel id>]_<series>.dat and dir/NAME.gp; throws std::runtime_error on I/O errors.
void WriteFigure(const std::string& dir, const Figure& figure);

/// Returns true if a gnuplot executable is on the PATH.
bool HaveGnuplot();

/// Runs gnuplot on dir/NAME.gp in dir; returns false and sets *error (with gnuplot's output) on failure.
bool DrawFigure(const std::string& dir, const std::string& name, std::string* error);

/// Returns true if the positive values span more than ratio (the case for a logarithmic axis).
bool SpansDecades(const std::vector<PlotSeries>& series, double ratio = 30.0);

}  // namespace sges::experiments
