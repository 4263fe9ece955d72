// Trains a linear policy with SGES on your own episodic task: an rl::Environment, the Trainer, two threads.
#include <cmath>
#include <iostream>
#include <memory>
#include <random>

#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/trainer.h"

// A point mass on a plane, pushed by a clipped force towards a goal: observation (position, velocity,
// goal - position), reward -|goal - position| per step, 100 steps. Reset draws the start from the seed.
class PointMass final : public sges::rl::Environment {
 public:
  std::string name() const override { return "PointMass"; }
  int observation_size() const override { return 6; }
  int action_size() const override { return 2; }
  int max_episode_steps() const override { return 100; }
  void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> start(-1.0, 1.0);
    position_ << start(rng), start(rng);
    velocity_.setZero();
    Observe(observation);
  }
  sges::rl::StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                            Eigen::Ref<Eigen::VectorXd> observation) override {
    velocity_ = 0.9 * velocity_ + 0.1 * action.cwiseMax(-1.0).cwiseMin(1.0);
    position_ += 0.1 * velocity_;
    Observe(observation);
    // A non-finite observation would end the episode as unstable; this task has none.
    return {-(goal_ - position_).norm(), /*done=*/false, /*unstable=*/false};
  }
  std::unique_ptr<sges::rl::Environment> Clone() const override { return std::make_unique<PointMass>(); }

 private:
  void Observe(Eigen::Ref<Eigen::VectorXd> observation) const {
    observation << position_, velocity_, goal_ - position_;
  }
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero(), velocity_ = Eigen::Vector2d::Zero();
  const Eigen::Vector2d goal_ = Eigen::Vector2d(0.5, -0.5);
};

int main() {
  // This task's own P, b, sigma, eta, k and Tw in a preset of its own, and the RL conventions of the authors'
  // code on top, as sges train uses them: the best b of P directions, values divided by their std, unit-norm
  // directions, momentum SGD (sges/rl/paper_options.h, docs/algorithms/sges.md).
  PointMass task;
  const sges::rl::RlPreset settings{
      task.name(),     /*learning_rate=*/0.2, /*sigma=*/0.2, /*num_directions=*/8,
      /*num_elite=*/4, /*subspace_dim=*/4,    /*warmup=*/8,  /*iterations=*/100,
      /*timesteps=*/0, /*from_paper=*/false};
  const sges::SgesOptions o = sges::rl::PaperSgesOptions(settings, /*seed=*/7);
  sges::rl::TrainerOptions t = sges::rl::PaperTrainerOptions(settings, /*seed=*/7);
  t.eval_every = 100;
  t.eval_episodes = 10;
  const int n = task.observation_size() * task.action_size();

  std::unique_ptr<sges::Evaluator> evaluator = sges::MakeEvaluator(/*threads=*/2);
  sges::rl::Trainer trainer(task.Clone(), sges::MakeSges(Eigen::VectorXd::Zero(n), o), t, evaluator.get());
  const double before = trainer.Evaluate(t.eval_episodes).mean;  // the zero policy: the mass stays put
  sges::rl::TrainRecord last;
  while (!trainer.Done()) last = trainer.Step();
  std::cout << "PointMass: return " << before << " with W = 0, " << last.eval.mean << " after "
            << last.iteration << " iterations (" << last.timesteps << " steps)\n";
  return last.eval.mean > before ? 0 : 1;  // exit status 1 if training did not improve the policy
}
