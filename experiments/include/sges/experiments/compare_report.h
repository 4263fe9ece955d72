// `sges compare`: the tables it writes (summary.csv, lr_selection.csv) and the report (report.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sges/experiments/compare_figures.h"
#include "sges/experiments/compare_results.h"

namespace sges::experiments {

/// How and where the comparison ran, for the report.
struct ReportContext {
  std::string command;               ///< The command line as invoked.
  std::string full_command;          ///< The same comparison with every setting spelled out.
  std::string commit;                ///< SGES_GIT_COMMIT of the build.
  std::string version;               ///< SGES_VERSION.
  std::string cpu;                   ///< CPU model.
  int cores = 1;                     ///< Logical cores available.
  int threads = 1;                   ///< Runs executed at once.
  std::string started;               ///< When it started (UTC).
  std::string load_start;            ///< Load averages when it started.
  std::string load_end;              ///< Load averages when it ended.
  double wall_seconds = 0.0;         ///< Total wall-clock time (of this invocation).
  std::size_t runs = 0;              ///< Runs executed or taken up again.
  int reused_runs = 0;               ///< Runs saved by an earlier, interrupted invocation (--resume).
  std::vector<FigureEntry> figures;  ///< The figures written.
  bool figures_drawn = false;        ///< Whether gnuplot drew the PNG and SVG files.
  std::string figures_note;          ///< Why not, if not.
};

/// The header of summary.csv.
const char* SummaryCsvHeader();
/// Writes summary.csv: one row per (function, algorithm); throws std::runtime_error on I/O errors.
void WriteSummaryCsv(const std::string& path, const std::vector<SummaryRow>& rows);
/// The header of lr_selection.csv.
const char* LrSelectionCsvHeader();
/// Writes lr_selection.csv: one row per (function, algorithm, candidate learning rate).
void WriteLrSelectionCsv(const std::string& path, const Comparison& comparison);
/// Writes report.md: settings, machine, tables, figures.
void WriteReport(const std::string& path, const Comparison& comparison, const std::vector<SummaryRow>& rows,
                 const ReportContext& context);

}  // namespace sges::experiments
