// IPOP- and BIPOP-CMA-ES: a strategy that runs CMA-ES (or sep-CMA-ES) and restarts it when its stop rules
// fire, until the run's budget is spent.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sges/cmaes/cmaes_base.h"
#include "sges/cmaes/cmaes_options.h"
#include "sges/cmaes/restart_run.h"
#include "sges/cmaes/restart_stop_rules.h"
#include "sges/strategy.h"

namespace sges {

/// The covariance model of the runs of a RestartingCmaes.
enum class CmaesModel {
  kFull,       ///< Cmaes.
  kSeparable,  ///< SepCmaes.
};

/// CMA-ES with restarts: IPOP (Auger & Hansen, CEC 2005) or BIPOP (Hansen, GECCO BBOB workshop 2009).
///
/// Each run is a Cmaes or SepCmaes; after every Tell, once the run's max_condition or one of the
/// RestartStopRules holds (or a small run has spent its own budget), the strategy starts the next run at
/// once, so that the next Ask is the new run's. Runs share the budget of the loop that drives the strategy,
/// which ends the whole run; iteration() counts the iterations of every run.
///
/// Run 0 has the options' population lambda_def and sigma0 (and their seed, so that until its first restart
/// the run is the one without restarts). Run r > 0 draws from Rng(seed, kRestart, r, .): its seed, and for
/// BIPOP two uniform numbers u_lambda, u_sigma (BipopDraws); it starts at x0, or at x0 + U[-spread,
/// spread]^n.
/// - IPOP: run r has population floor(lambda_def f^r) (f = increase_factor) and sigma0.
/// - BIPOP: the regime with fewer evaluations so far runs next (run 0 counts for neither, a tie goes to the
///   large regime, so restart 1 is large). A large run k (the k-th) has floor(lambda_def f^k) and sigma0; a
///   small run has lambda_s = floor(lambda_def (lambda_l / (2 lambda_def))^(u_lambda^2)) and sigma0
///   10^(-2 u_sigma), with lambda_l the population of the latest large run, and stops once it has spent half
///   of that large run's evaluations.
///
/// runs() records every run (regime, population, sigma0, first iteration, iterations, evaluations, the rule
/// that ended it), and SaveState saves it with the current run's state.
///
///   @inproceedings{auger2005restart, title={A Restart {CMA} Evolution Strategy With Increasing Population
///                  Size}, author={Auger, Anne and Hansen, Nikolaus}, booktitle={IEEE CEC}, year={2005}}
///   @inproceedings{hansen2009bipop, title={Benchmarking a {BI}-Population {CMA-ES} on the {BBOB}-2009
///                  Function Testbed}, author={Hansen, Nikolaus}, booktitle={GECCO Workshops}, year={2009}}
class RestartingCmaes final : public Strategy {
 public:
  /// Builds the strategy at x0 with its first run; throws std::invalid_argument (OptionError for an option)
  /// on invalid options or x0, or if options.restart.restarts is none.
  RestartingCmaes(Eigen::VectorXd x0, const CmaesOptions& options, CmaesModel model);

  /// Returns "ipop-cmaes", "bipop-cmaes", "ipop-sep-cmaes" or "bipop-sep-cmaes".
  std::string name() const override;
  int dimension() const override { return static_cast<int>(x0_.size()); }
  const CandidateBatch& Ask() override;
  void Tell(std::span<const double> values) override;
  const Eigen::VectorXd& current() const override { return run_->current(); }
  std::int64_t iteration() const override { return iteration_; }
  StrategyInfo info() const override { return run_->info(); }
  void SaveState(nlohmann::json* state) const override;
  void LoadState(const nlohmann::json& state) override;
  /// Returns why the current run stops when no restart follows it (max_restarts reached, or a population
  /// beyond 2^30), naming the rule; "" otherwise.
  std::string StopReason() const override;

  /// Returns every run so far, the current one last.
  const std::vector<RestartRun>& runs() const { return runs_; }
  /// Returns the current run's CMA-ES.
  const CmaesBase& model() const { return *run_; }
  /// Returns the stop rules of the current run.
  const RestartStopRules& stop_rules() const { return rules_; }
  /// Returns the options as given.
  const CmaesOptions& options() const { return options_; }

  /// Returns BIPOP's small population floor(lambda_def (lambda_large / (2 lambda_def))^(u^2)).
  static int SmallPopulation(int lambda_def, int lambda_large, double u);
  /// Returns BIPOP's small-run step size sigma0 10^(-2 u).
  static double SmallSigma0(double sigma0, double u);
  /// Returns the uniform numbers {u_lambda, u_sigma} in [0, 1) that restart r of a run seeded seed draws.
  static std::array<double, 2> BipopDraws(std::uint64_t seed, int restart);

 private:
  // The run that follows the runs in prior (its first_iteration, iterations and evaluations left 0), or
  // nullopt with *why set if none can (its population would exceed 2^30).
  std::optional<RestartRun> Plan(const std::vector<RestartRun>& prior, std::string* why) const;
  // Builds the CMA-ES of run (at its starting point, with its seed, population and sigma0).
  std::unique_ptr<CmaesBase> Build(const RestartRun& run) const;
  // What the stop rules read of the current run.
  CmaesRunView View() const;
  // The rule that ends the current run, or "".
  std::string Verdict() const;
  // Appends run and builds it as the current one.
  void Start(RestartRun run);
  // LoadState without the restore on failure.
  void LoadStateUnchecked(const nlohmann::json& state);

  CmaesOptions options_;
  CmaesModel model_;
  Eigen::VectorXd x0_;
  int lambda_def_;
  double sigma0_def_;
  std::vector<RestartRun> runs_;
  std::unique_ptr<CmaesBase> run_;
  RestartStopRules rules_;
  std::int64_t iteration_ = 0;
  std::string verdict_;   // Verdict() after the last Tell (a function of the state)
  CandidateBatch batch_;  // the current run's batch, numbered with iteration_
};

/// Builds CMA-ES at x0: a Cmaes, or a RestartingCmaes of Cmaes runs if options.restart.restarts is not none.
std::unique_ptr<Strategy> MakeCmaes(Eigen::VectorXd x0, const CmaesOptions& options);
/// Builds sep-CMA-ES at x0: a SepCmaes, or a RestartingCmaes of SepCmaes runs if options.restart.restarts is
/// not none.
std::unique_ptr<Strategy> MakeSepCmaes(Eigen::VectorXd x0, const CmaesOptions& options);

}  // namespace sges
