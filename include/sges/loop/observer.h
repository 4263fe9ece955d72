// Observer: what watches a Loop (stop rules, recorders, probes), with one hook per step of an iteration.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "sges/candidates.h"
#include "sges/loop/run_result.h"

namespace sges {

class Loop;

/// A rule's decision to end the run: why, and a sentence about it ("" for the loop's default sentence).
struct Stop {
  Termination termination = Termination::kUserStopped;  ///< Why the run ends.
  std::string message;                                  ///< Details; "" to let the loop say it.
};

/// Watches a Loop. Each hook is called on every observer in the order they were added; for the hooks that
/// may stop the run, the first stop ends it and the observers after it are not called for that step.
class Observer {
 public:
  virtual ~Observer() = default;
  /// Called once row 0 is in the history (recorded now or carried from the previous result).
  virtual std::optional<Stop> OnStart(const Loop& loop) { return std::nullopt; }
  /// Called before each iteration's Ask (stop rules, then probes that measure at the iterate).
  virtual std::optional<Stop> BeforeIteration(const Loop& loop) { return std::nullopt; }
  /// Called with the batch of Ask before it is evaluated; a stop ends the run without evaluating it.
  virtual std::optional<Stop> OnAsk(const Loop& loop, const CandidateBatch& batch) { return std::nullopt; }
  /// Called with the batch's values (counted in the result's evaluations) before Tell.
  virtual void OnValues(const Loop& loop, const CandidateBatch& batch, std::span<const double> values) {}
  /// Called after Tell to fill the new row's columns that this observer measures.
  virtual void Fill(const Loop& loop, IterationRecord* row) {}
  /// Called with every row as it joins the history (row 0 of a run that starts, then one per iteration).
  virtual void OnRow(const Loop& loop, const IterationRecord& row) {}
  /// Called after each iteration, once every observer has seen its row.
  virtual std::optional<Stop> OnIteration(const Loop& loop) { return std::nullopt; }
  /// Called once when the run ends, with the result complete.
  virtual void OnEnd(const Loop& loop) {}
};

}  // namespace sges
