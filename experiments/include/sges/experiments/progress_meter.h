// A one-line progress display for a list of runs of uneven length: what is running, how many are done,
// and the time left estimated from the runs of the same kind that have finished.
#pragma once

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace sges::experiments {

/// Reports run starts and ends on stderr: redrawn in place on a terminal, else one line per finished run.
class ProgressMeter {
 public:
  /// What decides a run's duration: the function and the algorithm.
  struct Key {
    std::string func;  ///< Function name.
    std::string algo;  ///< Algorithm name.
  };

  /// Tracks runs 0..keys.size()-1 executed workers at a time; prints to out (null: silent).
  ProgressMeter(std::vector<Key> keys, int workers, std::FILE* out);

  /// Records that run id has started; label says which run it is.
  void Started(int id, const std::string& label);
  /// Records that run id has finished after seconds.
  void Finished(int id, double seconds);
  /// Ends the display (a final newline on a terminal); later calls do nothing.
  void Close();
  /// Returns the estimated seconds left (negative if nothing has finished yet).
  double SecondsLeft() const;

 private:
  double EstimateLocked(int id) const;
  double SecondsLeftLocked() const;
  void PrintLocked();

  using Clock = std::chrono::steady_clock;
  std::vector<Key> keys_;
  int workers_;
  std::FILE* out_;
  bool terminal_;
  bool closed_ = false;
  mutable std::mutex mutex_;
  Clock::time_point start_;
  std::map<int, std::pair<std::string, Clock::time_point>> running_;
  std::vector<bool> done_;
  int num_done_ = 0;
  std::map<std::string, std::pair<double, int>> by_key_;   // func/algo -> (sum seconds, count)
  std::map<std::string, std::pair<double, int>> by_algo_;  // algo -> (sum seconds, count)
  std::map<std::string, std::pair<double, int>> by_func_;  // func -> (sum seconds, count)
  double sum_seconds_ = 0.0;
};

/// Formats seconds as "42s", "3m05s" or "1h02m".
std::string FormatDuration(double seconds);

}  // namespace sges::experiments
