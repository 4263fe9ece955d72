// The stop rules that end one CMA-ES run of a restart strategy (Hansen 2009), beside CMA-ES's max_condition.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>

namespace sges {

/// What the stop rules read of a CMA-ES run after a Tell.
struct CmaesRunView {
  const Eigen::VectorXd* mean = nullptr;  ///< m (n).
  double sigma = 0.0;                     ///< The step size.
  const Eigen::VectorXd* p_c = nullptr;   ///< The rank-one path (n).
  Eigen::VectorXd variances;              ///< The diagonal of C (n).
  const Eigen::MatrixXd* axes = nullptr;  ///< B, C's eigenvectors as columns; null: the coordinate axes.
  Eigen::VectorXd axis_lengths;           ///< D, the square roots of C's eigenvalues (n), in B's order.
};

/// The termination criteria of Hansen's BIPOP-CMA-ES on BBOB 2009 for one run of n, lambda and sigma0, which
/// a restart strategy uses to decide when to restart (a run without restarts does not use them):
///
/// - maxiter: t >= 100 + 50 (n + 3)^2 / sqrt(lambda) iterations;
/// - tolhistfun: the best values of the last 10 + ceil(30 n / lambda) iterations span less than 1e-12;
/// - equalfunvals: in more than a third of the last n iterations the best and the k-th best value were equal,
///   k = ceil(0.1 + lambda / 4);
/// - tolx: sigma max(|p_c,i|, sqrt(C_ii)) < 1e-12 sigma0 for every i;
/// - tolupsigma: sigma / sigma0 > 1e20 max_i D_i;
/// - stagnation: over the last W = min(max(ceil(0.2 t), 120 + ceil(30 n / lambda)), 20000) iterations, the
///   median of the most recent 30% of the best values is no better than that of the first 30%, and so for
///   the population's median values;
/// - noeffectaxis: m + 0.1 sigma D_i b_i == m for the axis i = t mod n;
/// - noeffectcoord: m_i + 0.2 sigma sqrt(C_ii) == m_i for some i.
///
/// A value that is NaN or infinite is recorded as +inf (CMA-ES ranks it last); the population's median is its
/// value of rank floor(lambda / 2), counting from 0.
class RestartStopRules {
 public:
  static constexpr double kTolHistFun = 1e-12;        ///< tolhistfun's span.
  static constexpr double kTolX = 1e-12;              ///< tolx's bound, times sigma0.
  static constexpr double kTolUpSigma = 1e20;         ///< tolupsigma's factor.
  static constexpr int kMaxStagnationWindow = 20000;  ///< The longest stagnation window, in iterations.

  /// Starts the rules of a run of dimension n >= 1, population lambda >= 2 and step size sigma0 > 0.
  RestartStopRules(int n, int lambda, double sigma0);

  /// Records the values of the iteration just told (lambda of them, in candidate order).
  void Record(std::span<const double> values);
  /// Returns the first rule above that holds for run, as "<rule>: <what, with the values>", or "".
  std::string Reason(const CmaesRunView& run) const;

  /// Returns the number of iterations recorded.
  std::int64_t iterations() const { return t_; }
  /// Returns maxiter's limit 100 + 50 (n + 3)^2 / sqrt(lambda).
  double max_iterations() const;
  /// Returns tolhistfun's history length 10 + ceil(30 n / lambda).
  int history_length() const;
  /// Returns the stagnation window W after t iterations.
  std::int64_t stagnation_window(std::int64_t t) const;
  /// Returns k of equalfunvals: the rank (from 1) compared with the best.
  int equal_rank() const;

  /// Writes the recorded histories.
  void Save(nlohmann::json* state) const;
  /// Restores what Save wrote after the given number of iterations; throws std::invalid_argument if it does
  /// not fit (the rules then stay as they were).
  void Load(const nlohmann::json& state, std::int64_t iterations);

 private:
  // Drops the history entries no later iteration reads.
  void Trim();

  int n_;
  int lambda_;
  double sigma0_;
  std::int64_t t_ = 0;
  std::deque<double> best_;    // best value of each of the last min(t, W(t)) iterations
  std::deque<double> median_;  // the population's median value, same iterations
  std::deque<bool> equal_;     // best == k-th best, for each of the last min(t, n) iterations
};

}  // namespace sges
