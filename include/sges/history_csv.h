// Writing and reading the per-iteration history as CSV.
#pragma once

#include <cstdint>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "sges/driver.h"

namespace sges {

/// The CSV header line (without newline):
/// iteration,evaluations,loss,alpha,subspace_fraction,cosine,variance,seconds.
const char* HistoryCsvHeader();
/// Writes the header and one line per record; NaN is written as an empty field.
void WriteHistoryCsv(std::ostream& out, const std::vector<IterationRecord>& history);
/// Writes the history to path atomically (a temporary file, flushed, then renamed); throws on I/O errors.
void WriteHistoryCsvFile(const std::string& path, const std::vector<IterationRecord>& history);
/// Reads a file written by WriteHistoryCsvFile or HistoryCsvAppender, at most max_rows rows of it (-1: all;
/// the lines after them are not read); throws std::runtime_error naming the line on bad input.
std::vector<IterationRecord> ReadHistoryCsvFile(const std::string& path, std::int64_t max_rows = -1);

/// Writes a history CSV one row at a time, flushing each, so that a run killed at any point leaves every
/// row it completed: the file grows with the run, instead of being rewritten at each checkpoint.
class HistoryCsvAppender {
 public:
  /// Writes the header and rows to path atomically (the rows a resumed run carries on), then appends;
  /// throws std::runtime_error if the file cannot be written.
  HistoryCsvAppender(const std::string& path, const std::vector<IterationRecord>& rows);
  /// Appends one row and flushes it; throws std::runtime_error naming the file if the write fails.
  void Append(const IterationRecord& row);

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace sges
