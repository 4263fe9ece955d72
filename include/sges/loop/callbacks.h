// Observers that hand a Loop's rows, iterations and checkpoints to a caller's functions (what RunOptions'
// on_row, on_iteration and on_checkpoint become).
#pragma once

#include <functional>
#include <utility>

#include "sges/loop/observer.h"
#include "sges/strategy.h"

namespace sges {

/// Calls a function with every row as it joins the history (row 0 included): where a front end appends it
/// to a file.
class RowCallback : public Observer {
 public:
  /// Takes the function.
  explicit RowCallback(std::function<void(const IterationRecord&)> fn) : fn_(std::move(fn)) {}
  void OnRow(const Loop& loop, const IterationRecord& row) override { fn_(row); }

 private:
  std::function<void(const IterationRecord&)> fn_;
};

/// Calls a function after every iteration with its row and the strategy; false stops the run
/// (kUserStopped).
class IterationCallback : public Observer {
 public:
  /// Takes the function.
  explicit IterationCallback(std::function<bool(const IterationRecord&, const Strategy&)> fn)
      : fn_(std::move(fn)) {}
  std::optional<Stop> OnIteration(const Loop& loop) override;

 private:
  std::function<bool(const IterationRecord&, const Strategy&)> fn_;
};

/// Calls a function with the result so far and the strategy every every iterations (0: never) and when
/// the run ends. Added last, so that an iteration that a rule stops is checkpointed once, at the end.
class Checkpointer : public Observer {
 public:
  /// Takes the period and the function.
  Checkpointer(int every, std::function<void(const RunResult&, const Strategy&)> fn)
      : every_(every), fn_(std::move(fn)) {}
  std::optional<Stop> OnIteration(const Loop& loop) override;
  void OnEnd(const Loop& loop) override;

 private:
  int every_;
  std::function<void(const RunResult&, const Strategy&)> fn_;
};

}  // namespace sges
