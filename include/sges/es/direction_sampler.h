// The one algorithm-specific piece of the gradient-estimating ES family: how directions are drawn.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>

#include "sges/core/noise_table.h"
#include "sges/core/rng.h"
#include "sges/es/direction_set.h"

namespace sges {

/// Which directions to draw: direction i (first_index <= i < first_index + count) comes from the
/// stream Rng(seed, domain, stream, i) and from slice i of the request's TableSlices, so any worker can
/// rebuild it from its key.
struct SampleRequest {
  std::uint64_t seed = 0;                                  ///< The run seed.
  RngDomain domain = RngDomain::kDirection;                ///< kDirection for the run, kVariance for probes.
  std::uint64_t stream = 0;                                ///< The iteration.
  std::uint64_t first_index = 0;                           ///< Key index of the first direction.
  int count = 0;                                           ///< Number of directions to append.
  const NoiseTable* table = nullptr;                       ///< Shared table full-space draws are sliced from.
  Normalization normalization = Normalization::kGaussian;  ///< How directions are scaled.

  /// Returns true if a sampler of dimension n can serve the request (a Normalization, a count of 0 or more,
  /// a table of at least n entries); otherwise writes the offending field and value to why.
  bool IsValid(int n, std::string* why) const;
};

/// Throws std::invalid_argument naming the field and value ("SampleRequest: normalization = 7 ...") unless
/// request.IsValid(n); the library's samplers check the request they are given (a sampler of the user's may
/// pass them one of its own).
void CheckSampleRequest(const SampleRequest& request, int n);

/// What a sampler learns from after each iteration.
struct SamplerFeedback {
  std::int64_t iteration = 0;                 ///< The iteration that just ended.
  const DirectionSet* directions = nullptr;   ///< The directions it used.
  std::span<const double> best_of_pair;       ///< min(f+, f-) per direction; NaN for a skipped pair.
  const Eigen::VectorXd* estimate = nullptr;  ///< The gradient estimate of the iteration.
};

/// Draws the search directions of one iteration and adapts from the results.
class DirectionSampler {
 public:
  virtual ~DirectionSampler() = default;
  /// Returns the sampler's name for reports.
  virtual std::string name() const = 0;
  /// Returns how many directions to draw when requested were asked for (ASEBO chooses its own).
  virtual int NumDirections(int requested) const { return requested; }
  /// Appends request.count directions to out; must depend only on the request and the sampler state.
  virtual void Sample(const SampleRequest& request, DirectionSet* out) = 0;
  /// Replaces v, a direction of the given origin, by Sigma^-1 v (Sigma: the sampling covariance).
  virtual void ApplyInverseCovariance(Origin origin, Eigen::Ref<Eigen::VectorXd> v) const {}
  /// Learns from the iteration that just ended (archive, alpha, covariance).
  virtual void Observe(const SamplerFeedback& feedback) {}
  /// Returns the current alpha (probability or weight of the subspace), or NaN if it has none.
  virtual double alpha() const { return std::numeric_limits<double>::quiet_NaN(); }
  /// Writes the sampler's mutable state.
  virtual void SaveState(nlohmann::json* state) const;
  /// Restores the state written by SaveState; throws std::invalid_argument if it does not fit.
  virtual void LoadState(const nlohmann::json& state);
};

/// The noise-table slices of one request's full-space directions.
///
/// Direction index reads n entries from (base + index * n) mod (size - n + 1), base drawn from
/// (seed, domain, stream): consecutive directions of an iteration take consecutive, disjoint slices, so an
/// iteration streams through one run of the table instead of jumping to a random place per direction
/// (random slices of a table larger than the cache ran the paper's Vanilla ES at twice the cost).
class TableSlices {
 public:
  /// Draws the base of request's run of slices of length n; run numbers independent runs of one request.
  /// Throws std::invalid_argument unless request has a table and 1 <= n <= its size.
  TableSlices(const SampleRequest& request, int n, int run = 0);
  /// Returns the offset of direction index's slice.
  std::int64_t offset(std::uint64_t index) const {
    return static_cast<std::int64_t>((base_ + (index % span_) * n_) % span_);
  }
  /// Returns direction index's slice (n entries).
  const double* operator()(std::uint64_t index) const { return table_->data(offset(index)); }

 private:
  const NoiseTable* table_;
  std::uint64_t base_;
  std::uint64_t span_;  // number of valid slice starts, size - n + 1
  std::uint64_t n_;
};

/// Returns how many distinct slices of n entries TableSlices gives in a row from a table of size entries.
///
/// Direction index i starts at (base + i n) mod (size - n + 1), so the starts repeat with period
/// (size - n + 1) / gcd(n, size - n + 1): 1 when the table holds just one slice, whatever the seed.
std::int64_t DistinctSlices(std::int64_t size, int n);

/// Appends the full-space direction raw (n entries of the noise table), scaled per request.normalization.
void AppendFullSpaceDirection(const double* raw, const SampleRequest& request, int n, DirectionSet* out);
/// Appends all request.count directions as full-space ones, direction i from slices(first_index + i).
void AppendFullSpaceDirections(const SampleRequest& request, const TableSlices& slices, int n,
                               DirectionSet* out);

}  // namespace sges
