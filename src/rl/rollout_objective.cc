#include "sges/rl/rollout_objective.h"

#include <stdexcept>
#include <string>

#include "core/enum_names.h"
#include "sges/core/format.h"
#include "sges/core/rng.h"

namespace sges::rl {
namespace {

// Throws std::invalid_argument naming who and the value unless mode is a RolloutMode.
void CheckMode(RolloutMode mode, const char* who) {
  if (mode != RolloutMode::kTrain && mode != RolloutMode::kEvaluate) {
    throw std::invalid_argument(std::string(who) + ": mode = " + std::to_string(static_cast<int>(mode)) +
                                " is not a RolloutMode (train or evaluate)");
  }
}

}  // namespace

namespace {
const internal::EnumNames<PairResets> kPairResets{
    "PairResets", {{PairResets::kShared, "shared"}, {PairResets::kIndependent, "independent"}}};
}  // namespace

std::string ToString(PairResets resets) { return kPairResets.Name(resets); }

PairResets PairResetsFromString(const std::string& text) { return kPairResets.Parse(text, "pair_resets"); }

RolloutObjective::RolloutObjective(std::unique_ptr<Environment> env, std::uint64_t seed, int max_steps,
                                   PairResets pair_resets, const std::vector<int>& hidden)
    : RolloutObjective(std::move(env), seed, max_steps, pair_resets, hidden,
                       std::make_shared<RolloutBatchState>()) {}

PolicyNetwork RolloutObjective::NetworkFor(const Environment* env, const std::vector<int>& hidden) {
  if (!env) throw std::invalid_argument("RolloutObjective: environment is null");
  return PolicyNetwork(env->observation_size(), env->action_size(), hidden);
}

RolloutObjective::RolloutObjective(std::unique_ptr<Environment> env, std::uint64_t seed, int max_steps,
                                   PairResets pair_resets, const std::vector<int>& hidden,
                                   std::shared_ptr<RolloutBatchState> batch)
    : env_(std::move(env)),
      seed_(seed),
      max_steps_(max_steps),
      pair_resets_(pair_resets),
      network_(NetworkFor(env_.get(), hidden)),
      batch_(std::move(batch)),
      scratch_(std::make_unique<RolloutScratch>()) {
  if (!env_) throw std::invalid_argument("RolloutObjective: environment is null");
  if (max_steps_ < 0) throw std::invalid_argument("RolloutObjective: max_steps must be >= 0");
  if (!kPairResets.Has(pair_resets_)) {
    throw std::invalid_argument("RolloutObjective: " + kPairResets.NotOne("pair_resets", pair_resets_));
  }
  if (max_steps_ == 0) max_steps_ = env_->max_episode_steps();
  if (batch_->filter.mean.size() == 0) batch_->filter = FilterSnapshot::Identity(env_->observation_size());
}

int RolloutObjective::dimension() const { return network_.parameter_count(); }

std::unique_ptr<Objective> RolloutObjective::Clone() const {
  return std::unique_ptr<Objective>(
      new RolloutObjective(env_->Clone(), seed_, max_steps_, pair_resets_, network_.hidden(), batch_));
}

void RolloutObjective::BeginBatch(int size, const FilterSnapshot& filter, RolloutMode mode) {
  CheckMode(mode, "RolloutObjective::BeginBatch");
  batch_->filter = filter;
  batch_->mode = mode;
  batch_->records.assign(static_cast<size_t>(size), RolloutRecord{EpisodeResult{}, RunningStat(0)});
  if (mode == RolloutMode::kTrain) {
    for (RolloutRecord& r : batch_->records) r.observed = RunningStat(env_->observation_size());
  }
}

std::uint64_t RolloutObjective::ResetSeed(RolloutMode mode, std::uint64_t iteration,
                                          std::uint32_t index) const {
  CheckMode(mode, "RolloutObjective::ResetSeed");
  const std::uint64_t b = (mode == RolloutMode::kTrain ? 0 : std::uint64_t{1} << 32) | index;
  return Rng(seed_, RngDomain::kEnvReset, iteration, b).NextU64();
}

double RolloutObjective::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& x, const EvalKey& key) const {
  const RolloutMode mode = batch_->mode;
  if (key.candidate >= batch_->records.size()) {
    throw std::logic_error("RolloutObjective: candidate " + std::to_string(key.candidate) +
                           " outside the batch begun (" + std::to_string(batch_->records.size()) + ")");
  }
  RolloutRecord& record = batch_->records[key.candidate];
  const bool shared = mode == RolloutMode::kTrain && pair_resets_ == PairResets::kShared;
  const std::uint32_t index = shared ? key.pair : key.candidate;
  record.episode =
      RunEpisode(*env_, network_, x, batch_->filter, ResetSeed(mode, key.iteration, index), max_steps_,
                 mode == RolloutMode::kTrain ? &record.observed : nullptr, scratch_.get());
  return -record.episode.total_return;
}

int RolloutObjective::side_size() const {
  return batch_->mode == RolloutMode::kTrain ? 4 + 2 * env_->observation_size() : 3;
}

void RolloutObjective::PackSide(int candidate, double* out) const {
  const RolloutRecord& r = batch_->records.at(static_cast<size_t>(candidate));
  out[0] = r.episode.total_return;
  out[1] = static_cast<double>(r.episode.steps);  // exact below 2^53
  out[2] = r.episode.unstable ? 1.0 : 0.0;
  if (batch_->mode != RolloutMode::kTrain) return;
  const int n = r.observed.size();
  out[3] = static_cast<double>(r.observed.count());
  Eigen::Map<Eigen::VectorXd>(out + 4, n) = r.observed.mean();
  Eigen::Map<Eigen::VectorXd>(out + 4 + n, n) = r.observed.m2();
}

void RolloutObjective::UnpackSide(int candidate, const double* in) const {
  RolloutRecord& r = batch_->records.at(static_cast<size_t>(candidate));
  r.episode.total_return = in[0];
  r.episode.steps = static_cast<std::int64_t>(in[1]);
  r.episode.unstable = in[2] != 0.0;
  if (batch_->mode != RolloutMode::kTrain) return;
  const int n = r.observed.size();
  r.observed.Assign(static_cast<std::int64_t>(in[3]), Eigen::Map<const Eigen::VectorXd>(in + 4, n),
                    Eigen::Map<const Eigen::VectorXd>(in + 4 + n, n));
}

}  // namespace sges::rl
