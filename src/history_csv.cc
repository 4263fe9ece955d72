#include "sges/history_csv.h"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sges/core/atomic_file.h"
#include "sges/core/format.h"

namespace sges {
namespace {

void Field(std::ostream& out, double v) {
  if (!std::isnan(v)) out << Str(v);
}

// from_chars reads back exactly what Str (to_chars) wrote, subnormals included, which std::stod rejects
// as out of range (a history whose variance or loss had reached 5e-324 could not be read back).
double ParseField(const std::string& s, const std::string& path, int line) {
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (error != std::errc() || end != s.data() + s.size()) {
    throw std::runtime_error(path + ":" + std::to_string(line) + ": not a number: '" + s + "'");
  }
  return v;
}

}  // namespace

const char* HistoryCsvHeader() {
  return "iteration,evaluations,loss,alpha,subspace_fraction,cosine,variance,seconds";
}

namespace {

// The columns after iteration and evaluations, in the header's order: the doubles of a record.
constexpr double IterationRecord::*kValueColumns[] = {
    &IterationRecord::loss,   &IterationRecord::alpha,    &IterationRecord::subspace_fraction,
    &IterationRecord::cosine, &IterationRecord::variance, &IterationRecord::seconds};
constexpr std::size_t kColumns = 2 + std::size(kValueColumns);

void WriteRow(std::ostream& out, const IterationRecord& r) {
  out << r.iteration << ',' << r.evaluations;
  for (double IterationRecord::*column : kValueColumns) {
    out << ',';
    Field(out, r.*column);
  }
  out << '\n';
}

}  // namespace

void WriteHistoryCsv(std::ostream& out, const std::vector<IterationRecord>& history) {
  out << HistoryCsvHeader() << '\n';
  for (const IterationRecord& r : history) WriteRow(out, r);
}

HistoryCsvAppender::HistoryCsvAppender(const std::string& path, const std::vector<IterationRecord>& rows)
    : path_(path) {
  WriteHistoryCsvFile(path, rows);
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error("cannot write '" + path + "'");
}

void HistoryCsvAppender::Append(const IterationRecord& row) {
  WriteRow(out_, row);
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write '" + path_ + "'");
}

void WriteHistoryCsvFile(const std::string& path, const std::vector<IterationRecord>& history) {
  std::ostringstream os;
  WriteHistoryCsv(os, history);
  WriteFileAtomically(path, os.str());
}

std::vector<IterationRecord> ReadHistoryCsvFile(const std::string& path, std::int64_t max_rows) {
  std::istringstream in(ReadFile(path));
  std::string line;
  if (!std::getline(in, line) || line != HistoryCsvHeader()) {
    throw std::runtime_error(path + ":1: expected the header '" + std::string(HistoryCsvHeader()) + "'");
  }
  std::vector<IterationRecord> rows;
  int number = 1;
  while ((max_rows < 0 || static_cast<std::int64_t>(rows.size()) < max_rows) && std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.push_back("");
    if (f.size() != kColumns) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected " +
                               std::to_string(kColumns) + " fields, got " + std::to_string(f.size()));
    }
    IterationRecord r;
    r.iteration = static_cast<std::int64_t>(ParseField(f[0], path, number));
    r.evaluations = static_cast<std::int64_t>(ParseField(f[1], path, number));
    for (std::size_t c = 2; c < kColumns; ++c) r.*kValueColumns[c - 2] = ParseField(f[c], path, number);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace sges
