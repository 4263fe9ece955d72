// What CMA-ES and sep-CMA-ES share: sampling z, ranking, the mean, both evolution paths and the step size.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "sges/cmaes/cmaes_options.h"
#include "sges/cmaes/cmaes_parameters.h"
#include "sges/core/box.h"
#include "sges/strategy.h"

namespace sges {

/// The (mu/mu_w, lambda)-CMA-ES loop of Hansen's tutorial with the covariance model left to a subclass.
///
/// Ask draws z_i ~ N(0, I_n) from Rng(seed, kStrategy, iteration, i), lets the model map it to y_i (with
/// y_i ~ N(0, C)) and offers x_i = m + sigma y_i. Tell ranks the values (NaN and infinities last, ties by
/// index), moves the mean by sigma <y>_w, updates p_sigma with C^{-1/2} <y>_w, p_c with the h_sigma stall
/// rule, hands the weighted update of C to the model, then applies cumulative step-size adaptation.
///
/// With bounds (CmaesOptions::bounds) the distribution lives on the unbounded genotype: each candidate is
/// offered as the phenotype TransformIntoBounds(m + sigma y_i), pycma's BoundTransform, and the update is
/// the one above, unchanged, on the genotypes. current() is then the phenotype of the mean, and the mean
/// starts at the genotype whose phenotype is x0 (projected onto the box if it is outside).
class CmaesBase : public Strategy {
 public:
  int dimension() const override { return static_cast<int>(mean_.size()); }
  const CandidateBatch& Ask() override;
  void Tell(std::span<const double> values) override;
  /// Returns the mean, or with bounds its phenotype (in the box).
  const Eigen::VectorXd& current() const override { return box_.bounded() ? phenotype_ : mean_; }
  std::int64_t iteration() const override { return iteration_; }
  StrategyInfo info() const override;
  void SaveState(nlohmann::json* state) const override;
  void LoadState(const nlohmann::json& state) override;
  /// Returns "<who>: condition number of C <c> > max_condition <m> at iteration <t>" once condition_number()
  /// exceeds a max_condition other than 0 (pycma's tolconditioncov), "" otherwise.
  std::string StopReason() const override;

  /// Returns the condition number of C as last measured (see the subclass), 1 at the start.
  virtual double condition_number() const = 0;
  /// Returns the mean m of the search distribution: the genotype, which with bounds may lie outside them.
  const Eigen::VectorXd& mean() const { return mean_; }
  /// Returns the box of the bounds (unbounded without them), with the boundary transformation.
  const Box& box() const { return box_; }
  /// Returns the current step size sigma.
  double sigma() const { return sigma_; }
  /// Returns the step-size evolution path p_sigma (n).
  const Eigen::VectorXd& sigma_path() const { return p_sigma_; }
  /// Returns the rank-one evolution path p_c (n).
  const Eigen::VectorXd& covariance_path() const { return p_c_; }
  /// Returns h_sigma of the last Tell (true before the first one).
  bool last_h_sigma() const { return h_sigma_; }
  /// Returns the strategy parameters in use (weights, learning rates).
  const CmaesParameters& parameters() const { return params_; }
  /// Returns the options as given.
  const CmaesOptions& options() const { return options_; }

 protected:
  /// What the model needs for its update of C, with the ranked samples in rank order.
  struct CovarianceUpdate {
    double decay = 1.0;                    ///< Factor on the old C: 1 + c1 delta(h_sigma) - c1 - c_mu sum w.
    double c1 = 0.0;                       ///< Weight of p_c p_c^T.
    const Eigen::VectorXd* p_c = nullptr;  ///< The rank-one path (n).
    std::vector<int> order;                ///< order[r] = candidate index of rank r (lambda entries).
    std::vector<double> weight;            ///< weight[r] = c_mu w_r, negative ones rescaled by n / ||z||^2.
    const Eigen::MatrixXd* y = nullptr;    ///< The samples y_i as columns (n x lambda), in candidate order.
  };

  /// A function giving the factor on c1 and c_mu for dimension n (1 for a full C).
  using CovarianceScale = double (*)(int n);

  /// Validates the options and sets up the state; who names the class in error messages.
  CmaesBase(const std::string& who, Eigen::VectorXd x0, const CmaesOptions& options, CovarianceScale scale);

  /// Writes y = A z column by column, for a factor A with A A^T = C (the model's current one).
  virtual void Transform(const Eigen::MatrixXd& z, Eigen::MatrixXd* y) const = 0;
  /// Writes C^{-1/2} A z (= C^{-1/2} y) for the z of a sample to out, e.g. B z for A = B D.
  virtual void Whiten(const Eigen::VectorXd& z, Eigen::VectorXd* out) const = 0;
  /// Applies C <- decay C + c1 p_c p_c^T + sum_r weight[r] y_{order[r]} y_{order[r]}^T.
  virtual void UpdateCovariance(const CovarianceUpdate& update) = 0;
  /// Called at the end of Tell with the number of completed iterations (for lazy work).
  virtual void EndIteration(std::int64_t completed) {}
  /// Writes the model's part of the state.
  virtual void SaveModel(nlohmann::json* model) const = 0;
  /// Restores what SaveModel wrote for a state after the given number of iterations; throws
  /// std::invalid_argument on a mismatch or a value no run produces.
  virtual void LoadModel(const nlohmann::json& model, std::int64_t iteration) = 0;
  /// Returns true if coordinate i of every sample y drawn so far was finite (then p_c[i] is finite too).
  virtual bool SampledFinitely(int i) const = 0;
  /// Returns the number of completed iterations at which condition_number() was measured.
  virtual std::int64_t condition_iteration() const = 0;

  /// Returns the class name given at construction.
  const std::string& who() const { return who_; }

 private:
  // LoadState without the restore on failure.
  void LoadStateUnchecked(const nlohmann::json& state);
  // With bounds, sets phenotype_ to the transformation of mean_.
  void UpdatePhenotype();

  std::string who_;
  CmaesOptions options_;
  CmaesParameters params_;
  Eigen::VectorXd mean_;
  Box box_;                    // unbounded without bounds
  Eigen::VectorXd phenotype_;  // with bounds: the transformation of mean_, a function of it
  double sigma_ = 0.0;
  Eigen::VectorXd p_sigma_;
  Eigen::VectorXd p_c_;
  std::int64_t iteration_ = 0;
  bool h_sigma_ = true;
  // Scratch of one iteration (not state: a pure function of the state and the seed).
  Eigen::MatrixXd z_;  // n x lambda
  Eigen::MatrixXd y_;  // n x lambda
  CandidateBatch batch_;
  CovarianceUpdate update_;
  Eigen::VectorXd z_w_, y_w_, white_;
  bool asked_ = false;
};

}  // namespace sges
