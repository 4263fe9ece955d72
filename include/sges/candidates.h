// A batch of candidate points described without materialising them: center + coefficient * direction.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "sges/core/box.h"
#include "sges/objective.h"

namespace sges {

/// Candidates of one iteration: point j is center + coefficient[j] * direction(direction_of[j]), brought
/// into box by its repair if the strategy has bounds.
///
/// Directions are n contiguous doubles owned by the strategy (a noise-table slice or a buffer) and stay
/// valid until the next Ask. Evaluators form each point in a per-worker buffer, so a batch costs no
/// n x m copy.
struct CandidateBatch {
  const Eigen::VectorXd* center = nullptr;  ///< The point around which candidates are placed (n).
  std::vector<const double*> directions;    ///< Raw direction vectors (n doubles each).
  std::vector<int> direction_of;            ///< Direction index of each candidate.
  std::vector<double> coefficient;          ///< Multiplier of each candidate's direction.
  std::vector<std::uint32_t> pair_of;       ///< Antithetic pair of each candidate (its own index if none).
  std::uint64_t iteration = 0;              ///< Iteration that produced the batch.
  const Box* box = nullptr;                 ///< The strategy's bounds, or null for none.

  /// Returns the number of candidates.
  int size() const { return static_cast<int>(direction_of.size()); }
  /// Returns the dimension n.
  int dimension() const { return static_cast<int>(center->size()); }
  /// Writes candidate j into out (n), in the box if there is one; throws std::invalid_argument if out has
  /// another size.
  void Point(int j, Eigen::Ref<Eigen::VectorXd> out) const {
    if (out.size() != center->size()) {
      throw std::invalid_argument("CandidateBatch::Point: out has size " + std::to_string(out.size()) +
                                  ", the candidates " + std::to_string(center->size()));
    }
    const Eigen::Map<const Eigen::VectorXd> d(directions[direction_of[j]], center->size());
    out = *center + coefficient[j] * d;
    if (box != nullptr) box->Repair(out);
  }
  /// Returns the evaluation key of candidate j.
  EvalKey key(int j) const { return EvalKey{iteration, static_cast<std::uint32_t>(j), pair_of[j]}; }
  /// Empties the batch, keeping its storage.
  void Clear() {
    directions.clear();
    direction_of.clear();
    coefficient.clear();
    pair_of.clear();
  }
};

}  // namespace sges
