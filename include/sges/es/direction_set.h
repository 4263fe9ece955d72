// The directions of one iteration: raw vectors, their scales and where each was drawn from.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace sges {

/// Where a direction was drawn from.
enum class Origin {
  kFullSpace,   ///< The whole space, N(0, I_n).
  kSubspace,    ///< The gradient subspace span(U).
  kComplement,  ///< The orthogonal complement of span(U).
};

/// Returns "full", "subspace" or "complement"; "invalid Origin (n)" for n outside them.
std::string ToString(Origin origin);

/// Direction i is scale[i] * raw[i], where raw[i] points at n contiguous doubles.
///
/// raw points either into a shared noise table or into buffer, which the set owns; both stay valid until
/// the set is refilled.
struct DirectionSet {
  std::vector<const double*> raw;  ///< Raw vectors (n doubles each).
  std::vector<double> scale;       ///< Scale applied to each raw vector.
  std::vector<Origin> origin;      ///< Where each direction was drawn from.
  Eigen::MatrixXd buffer;          ///< Storage for directions that had to be computed (n x columns).

  /// Returns the number of directions.
  int size() const { return static_cast<int>(raw.size()); }
  /// Returns direction i as a map of its raw vector (without the scale).
  Eigen::Map<const Eigen::VectorXd> Raw(int i, int n) const {
    return Eigen::Map<const Eigen::VectorXd>(raw[i], n);
  }
  /// Empties the set, keeping the buffer.
  void Clear() {
    raw.clear();
    scale.clear();
    origin.clear();
  }
  /// Returns true if the set holds count directions, each with a raw vector, a finite scale and an Origin;
  /// otherwise writes the offending field and value to why. The raw vectors' entries are not read.
  bool IsValid(int count, std::string* why) const;
};

/// How directions are scaled (paper section 4.3 and the authors' code).
enum class Normalization {
  kGaussian,   ///< E|eps|^2 = n: full-space N(0, I_n), subspace sqrt(n/k) U z (authors' black-box code).
  kExactNorm,  ///< |eps| = sqrt(n) exactly for every direction (authors' RL code).
};

/// Returns "gaussian" or "exact-norm"; "invalid Normalization (n)" for n outside them.
std::string ToString(Normalization normalization);
/// Parses "gaussian" or "exact-norm"; throws std::invalid_argument naming the value otherwise.
Normalization NormalizationFromString(const std::string& text);

}  // namespace sges
