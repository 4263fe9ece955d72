// Training on the point task (point_env.h) with the paper's RL conventions; shared by the trainer tests and
// the MPI evaluator's.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "point_env.h"
#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/trainer.h"

namespace sges::rl::testing {

/// The RL conventions of the authors' code (PaperSgesOptions) with settings for the 4 x 2 point task, from
/// start (the linear policy's zero by default).
inline std::unique_ptr<GradientEs> PointSges(std::uint64_t seed,
                                             const Eigen::VectorXd& start = Eigen::VectorXd::Zero(8)) {
  const RlPreset toy{"Point",
                     /*learning_rate=*/0.05,
                     /*sigma=*/0.1,
                     /*num_directions=*/8,
                     /*num_elite=*/4,
                     /*subspace_dim=*/3,
                     /*warmup=*/4,
                     /*iterations=*/0,
                     /*timesteps=*/0,
                     false};
  SgesOptions o = PaperSgesOptions(toy, seed);
  o.es.noise_table_size = NoiseTable::kBlockSize;
  return MakeSges(start, o);
}

/// Trainer options for the point task: seed 11, an evaluation of 6 episodes every 5 iterations.
inline TrainerOptions PointTrainerOptions(std::int64_t iterations) {
  TrainerOptions t;
  t.seed = 11;
  t.max_iterations = iterations;
  t.eval_every = 5;
  t.eval_episodes = 6;
  return t;
}

/// Returns a trainer of PointSges(3) on the point task for iterations, evaluating with ev.
inline std::unique_ptr<Trainer> MakePointTrainer(Evaluator& ev, std::int64_t iterations) {
  return std::make_unique<Trainer>(std::make_unique<PointEnv>(), PointSges(3),
                                   PointTrainerOptions(iterations), &ev);
}

/// Trains MakePointTrainer(ev, iterations) to the end; returns the rows and, when asked, the final weights
/// and the observation filter's mean.
inline std::vector<TrainRecord> TrainOnPoint(Evaluator& ev, std::int64_t iterations,
                                             Eigen::VectorXd* weights = nullptr,
                                             Eigen::VectorXd* filter_mean = nullptr) {
  const std::unique_ptr<Trainer> trainer = MakePointTrainer(ev, iterations);
  std::vector<TrainRecord> rows;
  while (!trainer->Done()) rows.push_back(trainer->Step());
  if (weights) *weights = trainer->strategy().current();
  if (filter_mean) *filter_mean = trainer->filter().snapshot().mean;
  return rows;
}

}  // namespace sges::rl::testing
