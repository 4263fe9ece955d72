// Running mean and variance of vectors, mergeable across workers (Welford; Chan et al. for merges).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>

namespace sges::rl {

/// Count, mean and sum of squared deviations of the vectors pushed so far.
class RunningStat {
 public:
  /// Creates an empty statistic for vectors of length n.
  explicit RunningStat(int n = 0);
  /// Adds one vector (length n).
  void Push(const Eigen::Ref<const Eigen::VectorXd>& x);
  /// Adds everything other has seen, as if its vectors had been pushed here (Chan et al. 1979).
  void Merge(const RunningStat& other);
  /// Forgets everything pushed.
  void Clear();
  /// Replaces the statistic by count, mean and m2 exactly as m2() and mean() report them (length n).
  void Assign(std::int64_t count, const Eigen::Ref<const Eigen::VectorXd>& mean,
              const Eigen::Ref<const Eigen::VectorXd>& m2);
  /// Returns the length of the vectors.
  int size() const { return static_cast<int>(mean_.size()); }
  /// Returns how many vectors were pushed.
  std::int64_t count() const { return count_; }
  /// Returns the mean (zeros when empty).
  const Eigen::VectorXd& mean() const { return mean_; }
  /// Returns the sum of squared deviations from the mean.
  const Eigen::VectorXd& m2() const { return m2_; }
  /// Returns the sample variance (m2 / (count - 1)); with one vector, mean^2 as ARS does; zeros when empty.
  Eigen::VectorXd Variance() const;
  /// Returns the square root of Variance().
  Eigen::VectorXd Std() const { return Variance().cwiseSqrt(); }
  /// Writes count, mean and m2 exactly.
  void SaveState(nlohmann::json* state) const;
  /// Restores what SaveState wrote; throws std::invalid_argument if the length differs, the count is negative
  /// or an m2 entry is below 0.
  void LoadState(const nlohmann::json& state);

 private:
  std::int64_t count_ = 0;
  Eigen::VectorXd mean_;
  Eigen::VectorXd m2_;
};

}  // namespace sges::rl
