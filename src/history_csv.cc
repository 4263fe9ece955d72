#include "sges/history_csv.h"

#include <charconv>
#include <cmath>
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

void WriteRow(std::ostream& out, const IterationRecord& r) {
  out << r.iteration << ',' << r.evaluations << ',';
  Field(out, r.loss);
  out << ',';
  Field(out, r.alpha);
  out << ',';
  Field(out, r.subspace_fraction);
  out << ',';
  Field(out, r.cosine);
  out << ',';
  Field(out, r.variance);
  out << ',';
  Field(out, r.seconds);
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
    if (f.size() != 8) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected 8 fields, got " +
                               std::to_string(f.size()));
    }
    IterationRecord r;
    r.iteration = static_cast<std::int64_t>(ParseField(f[0], path, number));
    r.evaluations = static_cast<std::int64_t>(ParseField(f[1], path, number));
    r.loss = ParseField(f[2], path, number);
    r.alpha = ParseField(f[3], path, number);
    r.subspace_fraction = ParseField(f[4], path, number);
    r.cosine = ParseField(f[5], path, number);
    r.variance = ParseField(f[6], path, number);
    r.seconds = ParseField(f[7], path, number);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace sges
