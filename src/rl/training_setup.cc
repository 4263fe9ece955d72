#include "sges/rl/training_setup.h"

#include <stdexcept>

#include "sges/core/option_error.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/presets.h"

namespace sges::rl {

bool IsTrainingPreset(const std::string& preset) {
  return preset == "paper" || preset == "authors-code" || preset == "none";
}

TrainingSetup MakeTrainingSetup(const Environment& env, const std::string& algo, const std::string& preset,
                                std::uint64_t seed, const std::map<std::string, OptionValue>& given) {
  if (!IsTrainingPreset(preset)) {
    throw std::invalid_argument("preset '" + preset + "' is not one of paper, authors-code, none");
  }
  const bool paper = preset != "none";  // the task's numbers apply
  const bool authors = preset == "authors-code";
  const bool ars = algo == "ars";
  // With preset none every number that differs between the tasks' presets is replaced below, so any
  // preset serves as the base; Swimmer-v2's also serves a task that has none (a Python task).
  const RlPreset task = !paper    ? PresetFor("Swimmer-v2")
                        : authors ? AuthorsCodePreset(env.name())
                                  : PresetFor(env.name());
  SgesOptions base = authors ? AuthorsCodeSgesOptions(env.name(), seed) : PaperSgesOptions(task, seed);
  TrainingSetup setup;
  TrainerOptions& t = setup.trainer;
  t = authors ? AuthorsCodeTrainerOptions(env.name(), seed) : PaperTrainerOptions(task, seed);
  if (!paper) {
    base.es.num_directions = 8;
    base.es.sigma = 0.02;
    base.step.learning_rate = 0.01;
    base.es.num_elite = 0;
    base.sampler.subspace_dim = 4;
    t.max_timesteps = 1000000;
    t.max_iterations = 0;
  }
  if (ars) {
    const VanillaEsOptions a = ArsOptions(task, seed);
    base.step.kind = a.step.kind;
    base.es.normalization = a.es.normalization;
    t.pair_resets = PairResets::kIndependent;
  }

  // The trainer's options first: the policy's hidden layers fix the number of parameters n.
  const auto& trainer_fields = TrainerOptions::Description();
  for (const auto& [key, value] : given) {
    if (key != "seed" && trainer_fields.Find(key) != nullptr) trainer_fields.Set(&t, key, value);
  }
  t.seed = seed;
  if (Refusal why; !t.IsValid(&why)) throw OptionError("TrainerOptions", why);
  setup.initial = InitialPolicy(env, t);

  // The preset's SGES options under every key (the other algorithms take the keys they have), then the
  // values given; the registry ignores the trainer's keys.
  StrategySettings& s = setup.strategy;
  s = StrategySettings{ars ? "es" : algo, seed, static_cast<int>(setup.initial.size()), {}};
  const auto& sges_fields = SgesOptions::Description();
  for (const auto& e : sges_fields.entries()) s.values[e.field.key] = e.get(base);
  for (const auto& [key, value] : given) {
    if (key != "seed" && trainer_fields.Find(key) == nullptr) s.values[key] = value;
  }
  if (!paper && given.count("warmup") == 0) {
    s.values["warmup"] = 2 * std::get<std::int64_t>(sges_fields.Find("k")->Checked(s.values["k"]));
  }
  return setup;
}

}  // namespace sges::rl
