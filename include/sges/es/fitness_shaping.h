// Fitness shaping: what the estimator reads in place of the raw values of a batch.
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

namespace sges {

/// How the estimator reads the values of a batch.
enum class FitnessShaping {
  kNone,           ///< The values themselves (the paper).
  kCenteredRanks,  ///< Each value's rank among the batch's, scaled to [-0.5, 0.5] (Salimans et al. 2017).
};

/// Returns every FitnessShaping with its name: "none", "centered-ranks".
const std::vector<std::pair<FitnessShaping, const char*>>& FitnessShapingNames();
/// Returns the name of shaping; "invalid FitnessShaping (n)" for n outside the enumerators.
std::string ToString(FitnessShaping shaping);
/// Parses a name of FitnessShapingNames(); throws std::invalid_argument naming the value otherwise.
FitnessShaping FitnessShapingFromString(const std::string& text);

/// Writes into out (the size of values) each value's centered rank rank / (N - 1) - 0.5, where rank 0 is the
/// lowest of the N values and equal values are ranked by position; 0 when N is 1. Values must be finite.
void CenteredRanks(std::span<const double> values, std::span<double> out);

}  // namespace sges
