// sges._sges.rl: linear policies trained by rl::Trainer on the built-in MuJoCo tasks or on a Python task with
// the Gymnasium interface, and evaluated.
#include <cmath>
#include <limits>

#include "common.h"
#include "sges/config.h"
#include "sges/es/factories.h"
#include "sges/eval/evaluator.h"
#include "sges/rl/environment.h"
#include "sges/rl/paper_options.h"
#include "sges/rl/presets.h"
#include "sges/rl/trainer.h"
#include "sges/rl/training_setup.h"
#if SGES_HAS_MUJOCO
#include "sges/mujoco/environments.h"
#include "sges/mujoco/error.h"
#endif

namespace sges::python {
namespace {

// Returns the length of space.shape (a Gymnasium Box), or throws py::value_error naming what.
int SizeOf(const py::object& env, const char* space) {
  if (!py::hasattr(env, space)) {
    throw py::value_error(std::string("sges.rl: the task has no ") + space +
                          " (a Gymnasium Box with a 1-D shape gives the sizes)");
  }
  const py::tuple shape = py::tuple(env.attr(space).attr("shape"));
  if (shape.size() != 1) {
    throw py::value_error(std::string("sges.rl: the task's ") + space + ".shape must be 1-D, not " +
                          py::repr(shape).cast<std::string>());
  }
  return shape[0].cast<int>();
}

// A Python task with the Gymnasium interface as an rl::Environment; every call holds the GIL. A Python
// exception raised by the task is kept in *error and surfaces as a std::runtime_error.
class PyEnvironment final : public rl::Environment {
 public:
  PyEnvironment(py::object env, std::shared_ptr<std::optional<py::error_already_set>> error)
      : env_(std::move(env)), error_(std::move(error)) {
    py::gil_scoped_acquire gil;
    observation_size_ = SizeOf(env_, "observation_space");
    action_size_ = SizeOf(env_, "action_space");
    max_steps_ = 1000;
    if (py::hasattr(env_, "spec") && !env_.attr("spec").is_none() &&
        py::hasattr(env_.attr("spec"), "max_episode_steps") &&
        !env_.attr("spec").attr("max_episode_steps").is_none()) {
      max_steps_ = env_.attr("spec").attr("max_episode_steps").cast<int>();
    } else if (py::hasattr(env_, "max_episode_steps")) {
      max_steps_ = env_.attr("max_episode_steps").cast<int>();
    }
    if (py::hasattr(env_, "spec") && !env_.attr("spec").is_none() && py::hasattr(env_.attr("spec"), "id")) {
      name_ = py::str(env_.attr("spec").attr("id")).cast<std::string>();
    } else if (py::hasattr(env_, "name")) {
      name_ = py::str(env_.attr("name")).cast<std::string>();
    } else {
      name_ = py::str(py::type::of(env_).attr("__name__")).cast<std::string>();
    }
    action_ = py::array_t<double>(action_size_);
  }
  ~PyEnvironment() override {
    py::gil_scoped_acquire gil;
    env_ = py::object();
    action_ = py::array_t<double>();
  }
  std::string name() const override { return name_; }
  int observation_size() const override { return observation_size_; }
  int action_size() const override { return action_size_; }
  int max_episode_steps() const override { return max_steps_; }
  void Reset(std::uint64_t seed, Eigen::Ref<Eigen::VectorXd> observation) override {
    py::gil_scoped_acquire gil;
    Guard([&] {
      py::object out = env_.attr("reset")(py::arg("seed") = seed);
      py::object obs = py::isinstance<py::tuple>(out) ? py::tuple(out)[0] : out;
      Copy(obs, observation, "reset");
    });
  }
  rl::StepResult Step(const Eigen::Ref<const Eigen::VectorXd>& action,
                      Eigen::Ref<Eigen::VectorXd> observation) override {
    py::gil_scoped_acquire gil;
    rl::StepResult r;
    Guard([&] {
      // A new array each step: the task may keep the action it was given.
      py::array_t<double> a(action_size_);
      std::copy(action.data(), action.data() + action_size_, a.mutable_data());
      const py::tuple out = py::tuple(env_.attr("step")(a));
      if (out.size() != 5) {
        throw py::value_error("sges.rl: step() must return (obs, reward, terminated, truncated, info), not " +
                              std::to_string(out.size()) + " values");
      }
      Copy(out[0], observation, "step");
      r.reward = out[1].cast<double>();
      r.done = py::bool_(out[2]).cast<bool>() || py::bool_(out[3]).cast<bool>();
      if (!observation.allFinite() || !std::isfinite(r.reward)) {
        r.unstable = true;
        r.done = true;
      }
    });
    return r;
  }
  std::unique_ptr<rl::Environment> Clone() const override {
    py::gil_scoped_acquire gil;
    py::object copy;
    Guard([&] { copy = py::module_::import("copy").attr("deepcopy")(env_); });
    return std::make_unique<PyEnvironment>(copy, error_);
  }

 private:
  template <class Fn>
  void Guard(Fn&& fn) const {
    try {
      fn();
    } catch (py::error_already_set& e) {
      const std::string what = e.what();
      if (!*error_) error_->emplace(std::move(e));
      throw std::runtime_error(what);
    } catch (const py::builtin_exception& e) {
      e.set_error();
      py::error_already_set err;
      const std::string what = err.what();
      if (!*error_) error_->emplace(std::move(err));
      throw std::runtime_error(what);
    }
  }
  void Copy(py::handle obs, Eigen::Ref<Eigen::VectorXd> out, const char* who) const {
    DoubleArray o = DoubleArray::ensure(obs);
    if (!o || o.size() != observation_size_) {
      PyErr_Clear();
      throw py::value_error(std::string("sges.rl: ") + who + "() must return an observation of " +
                            std::to_string(observation_size_) + " numbers");
    }
    std::copy(o.data(), o.data() + observation_size_, out.data());
  }

  py::object env_;
  std::shared_ptr<std::optional<py::error_already_set>> error_;
  std::string name_;
  int observation_size_ = 0, action_size_ = 0, max_steps_ = 1000;
  py::array_t<double> action_;
};

// The built-in task named name; throws py::value_error if there is none (or no MuJoCo in this build).
std::unique_ptr<rl::Environment> BuiltinEnvironment(const std::string& name) {
#if SGES_HAS_MUJOCO
  try {
    return mujoco::MakeEnvironment(name);
  } catch (const mujoco::LoadError& e) {
    throw py::value_error(std::string("sges.rl: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string("sges.rl: ") + e.what());
  }
#else
  throw py::value_error("sges.rl: this sges was built without MuJoCo: no task '" + name + "'");
#endif
}

struct Task {
  std::unique_ptr<rl::Environment> env;
  bool python = false;
  std::shared_ptr<std::optional<py::error_already_set>> error =
      std::make_shared<std::optional<py::error_already_set>>();
};

Task MakeTask(py::handle env) {
  Task t;
  if (py::isinstance<py::str>(env)) {
    t.env = BuiltinEnvironment(env.cast<std::string>());
  } else {
    t.python = true;
    t.env = std::make_unique<PyEnvironment>(py::reinterpret_borrow<py::object>(env), t.error);
  }
  return t;
}

// Raises the task's Python exception if it raised one, else a RuntimeError with what.
[[noreturn]] void RaiseTaskError(const Task& t, const std::string& what, const py::object& partial) {
  if (*t.error) {
    py::object exc = (*t.error)->value();
    try {
      if (py::hasattr(exc, "add_note")) exc.attr("add_note")("sges.rl: raised by the task during training");
      if (!partial.is_none()) exc.attr("history") = partial;
    } catch (py::error_already_set&) {
    }
    throw **t.error;
  }
  throw std::runtime_error(what);
}

constexpr const char* kColumns[] = {"iteration",         "timesteps",        "episodes",
                                    "train_return_mean", "eval_return_mean", "eval_return_std",
                                    "eval_return_min",   "eval_return_max",  "alpha",
                                    "unstable_episodes", "steps_per_second", "seconds"};

// Returns progress.csv's columns as a dict of arrays.
py::dict Progress(const std::vector<rl::TrainRecord>& rows) {
  const py::ssize_t n = static_cast<py::ssize_t>(rows.size());
  py::dict d;
  auto ints = [&](const char* k, auto get) {
    py::array_t<std::int64_t> a(n);
    for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = get(rows[static_cast<size_t>(i)]);
    d[k] = a;
  };
  auto reals = [&](const char* k, auto get) {
    py::array_t<double> a(n);
    for (py::ssize_t i = 0; i < n; ++i) a.mutable_at(i) = get(rows[static_cast<size_t>(i)]);
    d[k] = a;
  };
  ints(kColumns[0], [](const rl::TrainRecord& r) { return r.iteration; });
  ints(kColumns[1], [](const rl::TrainRecord& r) { return r.timesteps; });
  ints(kColumns[2], [](const rl::TrainRecord& r) { return r.episodes; });
  reals(kColumns[3], [](const rl::TrainRecord& r) { return r.train_return_mean; });
  reals(kColumns[4], [](const rl::TrainRecord& r) { return r.eval.episodes > 0 ? r.eval.mean : NAN; });
  reals(kColumns[5], [](const rl::TrainRecord& r) { return r.eval.episodes > 0 ? r.eval.std : NAN; });
  reals(kColumns[6], [](const rl::TrainRecord& r) { return r.eval.episodes > 0 ? r.eval.min : NAN; });
  reals(kColumns[7], [](const rl::TrainRecord& r) { return r.eval.episodes > 0 ? r.eval.max : NAN; });
  reals(kColumns[8], [](const rl::TrainRecord& r) { return r.alpha; });
  ints(kColumns[9], [](const rl::TrainRecord& r) { return r.unstable_episodes; });
  reals(kColumns[10], [](const rl::TrainRecord& r) { return r.steps_per_second; });
  reals(kColumns[11], [](const rl::TrainRecord& r) { return r.seconds; });
  return d;
}

py::dict Summary(const rl::ReturnSummary& s) {
  py::dict d;
  d["mean"] = s.mean;
  d["std"] = s.std;
  d["min"] = s.min;
  d["max"] = s.max;
  d["episodes"] = s.episodes;
  d["mean_steps"] = s.mean_steps;
  return d;
}

py::object JsonToPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// Trains as `sges train` does: the preset's options (or small ones with preset "none"), then those given.
py::dict Train(py::handle env, const std::string& algo_name, const std::string& preset_name,
               py::object seed_arg, int threads, py::object callback, const py::dict& kwargs) {
  const std::string who = "sges.rl.train";
  if (!rl::IsTrainingPreset(preset_name)) {
    throw py::value_error(who + ": preset='" + preset_name + "' is not one of paper, authors-code, none");
  }
  if (threads < 1)
    throw py::value_error(who + ": threads=" + std::to_string(threads) + " is refused: must be >= 1");
  const bool ars = algo_name == "ars";
  const Algorithm& algo = AlgorithmNamed(ars ? "es" : algo_name);
  // The keywords: the algorithm's options (SGES's too, which the presets set) and the trainer's.
  Algorithm accepted = algo;
  for (const OptionField& f : SgesOptions::Description().fields()) accepted.fields.push_back(f);
  for (const OptionField& f : rl::TrainerOptions::Description().fields()) accepted.fields.push_back(f);
  std::map<std::string, OptionValue> given = ValuesFromKwargs(accepted, kwargs, who);
  if (!seed_arg.is_none()) given["seed"] = ToOptionValue(seed_arg, "seed");
  const std::uint64_t seed = TakeSeed(&given, who);

  Task task = MakeTask(env);
  if (task.python) threads = 1;  // a Python task holds the GIL
  const rl::TrainingSetup setup =
      Refusing(who, [&] { return rl::MakeTrainingSetup(*task.env, algo_name, preset_name, seed, given); });
  const rl::TrainerOptions& t = setup.trainer;
  const std::string env_name = task.env->name();
  // CMA-ES reads the preset's pop from these values: lambda = 2 P unless lambda is given.
  BuiltStrategy built = Build(setup.strategy, setup.initial, who);
  std::unique_ptr<Evaluator> evaluator = MakeEvaluator(threads);
  std::vector<rl::TrainRecord> rows;
  bool interrupted = false;
  std::unique_ptr<rl::Trainer> trainer_owner;
  Refusing(who, [&] {
    trainer_owner =
        std::make_unique<rl::Trainer>(std::move(task.env), std::move(built.strategy), t, evaluator.get());
  });
  rl::Trainer& trainer = *trainer_owner;
  try {
    while (!trainer.Done()) {
      rl::TrainRecord row;
      if (task.python) {
        row = trainer.Step();
      } else {
        py::gil_scoped_release release;
        row = trainer.Step();
      }
      rows.push_back(row);
      if (PyErr_CheckSignals() != 0) {
        py::error_already_set e;
        if (e.matches(PyExc_KeyboardInterrupt)) {
          interrupted = true;
          break;
        }
        throw e;
      }
      if (!callback.is_none()) {
        py::dict r;
        const py::dict last = Progress({row});
        for (const auto& [k, v] : last) r[k] = v.attr("item")(0);
        try {
          if (callback(r).is(py::bool_(false))) break;
        } catch (py::error_already_set& e) {
          if (e.matches(PyExc_StopIteration)) break;
          if (e.matches(PyExc_KeyboardInterrupt)) {  // Ctrl-C while the callback ran
            interrupted = true;
            break;
          }
          throw;
        }
      }
    }
  } catch (py::error_already_set&) {
    throw;
  } catch (const NonFiniteUpdate& e) {
    throw py::value_error(who + ": " + e.what());
  } catch (const std::exception& e) {
    // Ctrl-C while the task's Python code ran: the iteration it interrupted is dropped (its Tell never
    // came, so the policy is the last complete iteration's) and the training so far is returned.
    if (!*task.error || !(*task.error)->matches(PyExc_KeyboardInterrupt)) {
      RaiseTaskError(task, e.what(), Progress(rows));
    }
    task.error->reset();
    interrupted = true;
  }
  py::dict out;
  out["history"] = Progress(rows);
  out["policy"] = JsonToPython(trainer.PolicyJson({{"algo", ars ? "ars" : algo.name}, {"seed", seed}}));
  std::string stop = trainer.StopReason();
  if (interrupted) stop = "interrupted (KeyboardInterrupt)";
  out["stop"] = stop;
  nlohmann::json options = rl::TrainerOptions::Description().ToJson(t);
  options.update(built.options);
  options["env"] = env_name;
  options["algo"] = ars ? "ars" : algo.name;
  options["preset"] = preset_name;
  options["seed"] = seed;
  out["options"] = JsonToPython(options);
  out["seed"] = seed;
  return out;
}

py::dict Evaluate(const std::string& policy_json, py::handle env, int episodes, std::uint64_t seed,
                  int threads) {
  const std::string who = "sges.rl.evaluate";
  if (episodes < 1) throw py::value_error(who + ": episodes=" + std::to_string(episodes) + " must be >= 1");
  if (threads < 1) throw py::value_error(who + ": threads=" + std::to_string(threads) + " must be >= 1");
  const rl::Policy policy =
      Refusing(who, [&] { return rl::Policy::FromJson(ParseJson(policy_json, who + ": policy")); });
  Task task = py::isinstance<py::none>(env) ? MakeTask(py::str(policy.env)) : MakeTask(env);
  if (task.python) threads = 1;
  std::unique_ptr<Evaluator> evaluator = MakeEvaluator(threads);
  try {
    rl::ReturnSummary s;
    if (task.python) {
      s = rl::EvaluatePolicy(policy, std::move(task.env), seed, episodes, evaluator.get());
    } else {
      py::gil_scoped_release release;
      s = rl::EvaluatePolicy(policy, std::move(task.env), seed, episodes, evaluator.get());
    }
    return Summary(s);
  } catch (const std::invalid_argument& e) {
    if (*task.error) RaiseTaskError(task, e.what(), py::none());
    throw py::value_error(who + ": " + e.what());
  } catch (const std::exception& e) {
    RaiseTaskError(task, e.what(), py::none());
  }
}

}  // namespace

void BindRl(py::module_& m) {
  py::module_ rm = m.def_submodule("rl", "Linear and MLP policies trained by the RL trainer.");
  rm.attr("HAS_MUJOCO") = py::bool_(SGES_HAS_MUJOCO != 0);
  rm.attr("PROGRESS_COLUMNS") =
      py::make_tuple(kColumns[0], kColumns[1], kColumns[2], kColumns[3], kColumns[4], kColumns[5],
                     kColumns[6], kColumns[7], kColumns[8], kColumns[9], kColumns[10], kColumns[11]);
  py::list tasks;
  for (const rl::RlPreset& p : rl::Presets()) tasks.append(p.env);
  rm.attr("TASKS") = tasks;
  rm.def("_train", &Train, py::arg("env"), py::arg("algo"), py::arg("preset"), py::arg("seed"),
         py::arg("threads"), py::arg("callback"), py::arg("options"), "The trainer behind sges.rl.train.");
  rm.def("_evaluate", &Evaluate, py::arg("policy_json"), py::arg("env"), py::arg("episodes"), py::arg("seed"),
         py::arg("threads"), "The evaluation behind sges.rl.evaluate.");
}

}  // namespace sges::python
