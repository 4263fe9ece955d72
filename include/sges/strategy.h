// The ask/tell interface every strategy implements.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <stdexcept>
#include <string>

#include "sges/candidates.h"

namespace sges {

/// What a strategy reports about its last completed iteration (NaN where it does not apply).
struct StrategyInfo {
  double alpha = std::numeric_limits<double>::quiet_NaN();              ///< Subspace probability or weight.
  double subspace_fraction = std::numeric_limits<double>::quiet_NaN();  ///< Share of subspace directions.
  double sigma = std::numeric_limits<double>::quiet_NaN();              ///< Perturbation or step size.
  int num_directions = 0;                                               ///< Directions (or samples) used.
  const Eigen::VectorXd* estimate = nullptr;  ///< The last gradient estimate, if the strategy makes one.
};

/// Thrown by Tell when finite values would make a non-finite update (their differences overflow a double);
/// the iterate and the search distribution are left as they were before that Tell.
class NonFiniteUpdate : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A strategy: Ask for candidates, evaluate them, Tell their values, repeat.
class Strategy {
 public:
  virtual ~Strategy() = default;
  /// Returns the strategy's short name ("sges", "es", ...).
  virtual std::string name() const = 0;
  /// Returns the dimension n of the search space.
  virtual int dimension() const = 0;
  /// Returns the candidates of the next iteration; valid until the next Ask or Tell.
  virtual const CandidateBatch& Ask() = 0;
  /// Takes the values of the candidates of the last Ask (one per candidate) and updates the state.
  ///
  /// Throws std::logic_error without a matching Ask, std::invalid_argument for a wrong number of values and
  /// NonFiniteUpdate if the update would not be finite.
  virtual void Tell(std::span<const double> values) = 0;
  /// Returns the current iterate (the mean of the search distribution).
  virtual const Eigen::VectorXd& current() const = 0;
  /// Returns the number of completed iterations.
  virtual std::int64_t iteration() const = 0;
  /// Returns diagnostics of the last completed iteration.
  virtual StrategyInfo info() const = 0;
  /// Writes the complete mutable state (enough to continue bit-identically).
  virtual void SaveState(nlohmann::json* state) const = 0;
  /// Restores what SaveState wrote; throws std::invalid_argument if it does not fit this strategy or holds a
  /// value no run produces (the built-in strategies then stay as they were).
  virtual void LoadState(const nlohmann::json& state) = 0;
  /// Returns why the strategy cannot usefully go on (a sentence naming the rule and the values), or "" to go
  /// on; a function of the state (LoadState restores it). Minimize then ends the run with
  /// Termination::kStrategyStopped; Ask and Tell still work.
  virtual std::string StopReason() const { return {}; }

  /// Returns true if the strategy estimates gradients and supports the variance probe below.
  virtual bool has_estimator() const { return false; }
  /// Returns an independent batch at the current iterate for repeat r of the variance probe; no state change.
  virtual const CandidateBatch& AskProbe(int repeat);
  /// Returns the gradient estimate from the values of the last AskProbe; no state change.
  virtual Eigen::VectorXd ProbeEstimate(std::span<const double> values);
};

}  // namespace sges
