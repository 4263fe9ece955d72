#include "sges/experiments/progress_meter.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace sges::experiments {

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof(buf), "%lds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

ProgressMeter::ProgressMeter(std::vector<Key> keys, int workers, std::FILE* out)
    : keys_(std::move(keys)),
      workers_(std::max(1, workers)),
      out_(out),
      terminal_(out != nullptr && isatty(fileno(out))),
      start_(Clock::now()),
      done_(keys_.size(), false) {}

void ProgressMeter::Started(int id, const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_[id] = {label, Clock::now()};
  // A log (not a terminal) gets one line per finished run; a terminal's single line also shows each start.
  if (terminal_) PrintLocked();
}

void ProgressMeter::Finished(int id, double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_.erase(id);
  if (id >= 0 && id < static_cast<int>(done_.size()) && !done_[id]) {
    done_[id] = true;
    ++num_done_;
    const Key& key = keys_[id];
    auto& k = by_key_[key.func + "/" + key.algo];
    k.first += seconds;
    ++k.second;
    auto& a = by_algo_[key.algo];
    a.first += seconds;
    ++a.second;
    auto& f = by_func_[key.func];
    f.first += seconds;
    ++f.second;
    sum_seconds_ += seconds;
  }
  PrintLocked();
}

void ProgressMeter::Close() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) return;
  closed_ = true;
  if (out_ != nullptr && terminal_) std::fputc('\n', out_);
  if (out_ != nullptr) std::fflush(out_);
}

double ProgressMeter::EstimateLocked(int id) const {
  const Key& key = keys_[id];
  if (auto it = by_key_.find(key.func + "/" + key.algo); it != by_key_.end()) {
    return it->second.first / it->second.second;
  }
  // An unseen pair: the algorithm's mean time scaled by how slow the function has been relative to the rest.
  const double overall = sum_seconds_ / num_done_;
  const auto a = by_algo_.find(key.algo);
  const auto f = by_func_.find(key.func);
  const double algo_mean = a != by_algo_.end() ? a->second.first / a->second.second : overall;
  const double func_factor =
      f != by_func_.end() && overall > 0 ? (f->second.first / f->second.second) / overall : 1.0;
  return algo_mean * func_factor;
}

double ProgressMeter::SecondsLeftLocked() const {
  if (num_done_ == 0) return -1.0;
  const auto now = Clock::now();
  double work = 0.0;
  for (int id = 0; id < static_cast<int>(keys_.size()); ++id) {
    if (done_[id]) continue;
    double estimate = EstimateLocked(id);
    if (auto it = running_.find(id); it != running_.end()) {
      estimate = std::max(0.0, estimate - std::chrono::duration<double>(now - it->second.second).count());
    }
    work += estimate;
  }
  return work / workers_;
}

double ProgressMeter::SecondsLeft() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return SecondsLeftLocked();
}

void ProgressMeter::PrintLocked() {
  if (out_ == nullptr) return;
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  const int total = static_cast<int>(keys_.size());
  const double left = SecondsLeftLocked();
  // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "literal" + std::string&&.
  std::string line = "[";
  line += std::to_string(num_done_);
  line += '/';
  line += std::to_string(total);
  line += " done] elapsed ";
  line += FormatDuration(elapsed);
  line += ", ";
  if (left < 0) {
    line += "time left ?";
  } else {
    line += '~';
    line += FormatDuration(left);
    line += " left";
  }
  if (!running_.empty()) {
    line += " | running: ";
    bool first = true;
    for (const auto& [id, entry] : running_) {
      line += (first ? "" : "; ") + entry.first;
      first = false;
    }
  }
  if (terminal_) {
    winsize size{};
    const std::size_t width =
        ioctl(fileno(out_), TIOCGWINSZ, &size) == 0 && size.ws_col > 10 ? size.ws_col : 120;
    if (line.size() >= width) line = line.substr(0, width - 4) + "...";
    std::fprintf(out_, "\r\033[K%s", line.c_str());
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

}  // namespace sges::experiments
