// Trains a linear Swimmer-v2 policy with SGES as the paper did (its settings and 5e5-step budget), through
// the library: about 10 s on 2 threads.
#include <cstdint>
#include <iostream>
#include <memory>

#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/mujoco/environments.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/trainer.h"

int main() {
  const sges::rl::RlPreset& preset = sges::rl::PresetFor("Swimmer-v2");
  const std::uint64_t seed = 2016;
  // The authors' settings for the task: P, b, sigma, eta, k and Tw from the preset, and their RL conventions
  // (what `sges train --env Swimmer-v2 --algo sges --preset paper --seed 2016` runs).
  const sges::SgesOptions options = sges::rl::PaperSgesOptions(preset, seed);
  // The preset's budget: the run stops at 5e5 steps (250 iterations). Evaluations at the end and every 10
  // iterations, of 5 episodes each.
  sges::rl::TrainerOptions t = sges::rl::PaperTrainerOptions(preset, seed);
  t.eval_episodes = 5;

  std::unique_ptr<sges::rl::Environment> env = sges::mujoco::MakeEnvironment(preset.env);
  const int n = env->observation_size() * env->action_size();
  std::unique_ptr<sges::Evaluator> evaluator = sges::MakeEvaluator(/*threads=*/2);
  sges::rl::Trainer trainer(std::move(env), sges::MakeSges(Eigen::VectorXd::Zero(n), options), t,
                            evaluator.get());
  const double before = trainer.Evaluate(t.eval_episodes).mean;  // the zero policy
  sges::rl::TrainRecord last;
  while (!trainer.Done()) last = trainer.Step();
  std::cout << preset.env << ": return " << before << " with W = 0, " << last.eval.mean << " after "
            << last.iteration << " iterations (" << last.timesteps << " steps)\n";
  return last.eval.mean > before ? 0 : 1;  // exit status 1 if training did not improve the policy
}
