// `sges compare`: which figures a comparison draws (the paper's Fig. 1, Fig. 2a-c and the alpha curves).
#pragma once

#include <string>
#include <vector>

#include "sges/experiments/compare_results.h"

namespace sges::experiments {

/// A figure of the comparison, for the report.
struct FigureEntry {
  std::string name;     ///< File stem in the figures directory.
  std::string caption;  ///< What it shows.
};

/// Writes the data files and gnuplot scripts of every figure the comparison has data for into dir.
std::vector<FigureEntry> WriteComparisonFigures(const std::string& dir, const Comparison& comparison);

}  // namespace sges::experiments
