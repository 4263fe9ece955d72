// Options of CMA-ES and sep-CMA-ES: what a user chooses (the learning rates follow from n and lambda).
#pragma once

#include <cstdint>
#include <string>

#include "sges/cmaes/restart_options.h"
#include "sges/core/bounds_options.h"
#include "sges/core/options_description.h"

namespace sges {

/// Options shared by Cmaes and SepCmaes; zero values are "derive from n" as documented per field.
struct CmaesOptions {
  std::uint64_t seed = 0;  ///< Run seed; candidate i of iteration t is a function of (seed, t, i, state).
  int population = 0;      ///< lambda: candidates per iteration, >= 2; 0 means 4 + floor(3 ln n).
  double sigma0 = 0.0;     ///< Initial step size sigma0 > 0; 0 means the paper's 0.01 / sqrt(n).
  bool active = true;  ///< Negative weights for the lambda - mu worst (the tutorial's and pycma's default).
  double eigen_gap =
      0.0;          ///< Generations between eigendecompositions (Cmaes); 0: min(lambda,n)/(c1+cmu)/n/10.
  int threads = 1;  ///< Threads for Cmaes's n x n matrix products, >= 1; results do not depend on it.
  /// Stop (StopReason) once the condition number of C exceeds this, pycma's tolconditioncov; 0: never.
  double max_condition = 1e14;
  /// Restarts (IPOP, BIPOP) once the stop rules fire; Cmaes and SepCmaes refuse any but none (MakeCmaes,
  /// MakeSepCmaes build a RestartingCmaes for them).
  RestartOptions restart;
  /// Box bounds on the candidates, by pycma's boundary transformation of the sampled genotypes; none by
  /// default.
  BoundsOptions bounds;

  /// Returns the description of the fields: keys, docs, defaults and checks.
  static const OptionsDescription<CmaesOptions>& Description();
  /// Returns true if usable; otherwise writes the offending field and its value to why.
  bool IsValid(Refusal* why = nullptr) const;
  /// Returns true if usable for dimension n (the bounds' sizes included); otherwise writes the offending
  /// field and its value to why.
  bool IsValid(int n, Refusal* why) const;
  /// Returns lambda for dimension n (population, or 4 + floor(3 ln n) if it is 0).
  int ResolvedPopulation(int n) const;
  /// Returns sigma0 for dimension n (sigma0, or 0.01 / sqrt(n) if it is 0).
  double ResolvedSigma0(int n) const;
};

}  // namespace sges
