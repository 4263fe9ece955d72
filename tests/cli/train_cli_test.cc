// `sges train` end to end: resume after kill -9 and SIGINT, bad input refused with status 2.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_support.h"
#include "dead_pid.h"
#include "scratch_dir.h"
#include "sges/checkpoint.h"
#include "sges/config.h"

namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) { return sges_test::EmptyScratchDir("sges_train", name); }

pid_t Spawn(std::vector<std::string> args, const std::string& model_dir = SGES_MODEL_DIR_SOURCE) {
  return sges_test::SpawnSges(std::move(args), {{"SGES_MODEL_DIR", model_dir}});
}
using sges_test::Wait;

// progress.csv without its timing columns (steps_per_second, seconds).
std::string Progress(const fs::path& dir) {
  std::istringstream in(sges_test::ReadFile(dir / "progress.csv"));
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) {
    for (int k = 0; k < 2; ++k) line = line.substr(0, line.rfind(','));
    out << line << '\n';
  }
  return out.str();
}

const std::vector<std::string> kTrain = {"train",
                                         "--env",
                                         "HalfCheetah-v2",
                                         "--seed",
                                         "4",
                                         "--timesteps",
                                         "64000",
                                         "--pop",
                                         "4",
                                         "--elite",
                                         "4",
                                         "--k",
                                         "2",
                                         "--warmup",
                                         "4",
                                         "--checkpoint-every",
                                         "2",
                                         "--eval-every",
                                         "4",
                                         "--eval-episodes",
                                         "2",
                                         "--quiet"};

std::vector<std::string> With(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

void SignalAfterCheckpoint(pid_t pid, const fs::path& dir, int sig) {
  for (int i = 0; i < 6000 && !fs::exists(dir / "checkpoint.ckpt"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(fs::exists(dir / "checkpoint.ckpt"));
  kill(pid, sig);
}

class TrainCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!SGES_HAS_MUJOCO) GTEST_SKIP() << "sges was built without MuJoCo";
  }
};

TEST_F(TrainCli, KilledAndInterruptedTrainingsResumeBitIdentically) {
  const fs::path full = Dir("full"), killed = Dir("killed"), stopped = Dir("stopped");
  ASSERT_EQ(Wait(Spawn(With(kTrain, {"--out", full.string()}))), 0);
  pid_t pid = Spawn(With(kTrain, {"--out", killed.string()}));
  SignalAfterCheckpoint(pid, killed, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  // The temporaries of a process killed while it wrote a file (here made up): the resume removes those of
  // the run's files whose process is gone, and nothing else.
  const std::string dead = std::to_string(sges_test::DeadPid()), live = std::to_string(::getpid());
  const std::vector<std::string> stale = {"checkpoint.ckpt.tmp." + dead, "policy.json.tmp." + dead,
                                          "config.json.tmp." + dead};
  const std::vector<std::string> kept = {"checkpoint.ckpt.tmp." + live, "notes.txt.tmp." + dead};
  for (const auto& name : stale) std::ofstream(killed / name) << "x";
  for (const auto& name : kept) std::ofstream(killed / name) << "x";
  ASSERT_EQ(Wait(Spawn({"train", "--resume", killed.string(), "--threads", "2", "--quiet"})), 0);
  for (const auto& name : stale) EXPECT_FALSE(fs::exists(killed / name)) << name;
  for (const auto& name : kept) EXPECT_TRUE(fs::exists(killed / name)) << name;
  EXPECT_EQ(Progress(killed), Progress(full));
  EXPECT_EQ(sges_test::ReadFile(killed / "policy.json"), sges_test::ReadFile(full / "policy.json"));
  pid = Spawn(With(kTrain, {"--out", stopped.string()}));
  for (int i = 0; i < 6000 && !fs::exists(stopped / "checkpoint.ckpt"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // While it trains, a second process may not write its directory.
  EXPECT_EQ(Wait(Spawn({"train", "--resume", stopped.string(), "--quiet"})), 2);
  SignalAfterCheckpoint(pid, stopped, SIGINT);
  EXPECT_EQ(Wait(pid), 128 + SIGINT);
  ASSERT_EQ(Wait(Spawn({"train", "--resume", stopped.string(), "--quiet"})), 0);
  EXPECT_EQ(sges_test::ReadFile(stopped / "policy.json"), sges_test::ReadFile(full / "policy.json"));
  // The finished run is not started again, and its directory is not overwritten without --force.
  EXPECT_EQ(Wait(Spawn({"train", "--resume", full.string(), "--quiet"})), 0);
  EXPECT_EQ(Wait(Spawn(With(kTrain, {"--out", full.string()}))), 2);
}

// The first four columns of progress.csv (iteration, timesteps, episodes, train_return_mean), row by row.
std::vector<std::string> TrainingColumns(const fs::path& dir) {
  std::istringstream in(sges_test::ReadFile(dir / "progress.csv"));
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    size_t end = 0;
    for (int k = 0; k < 4; ++k) end = line.find(',', end) + 1;
    rows.push_back(line.substr(0, end));
  }
  return rows;
}

std::vector<std::string> WithTimesteps(std::vector<std::string> a, const std::string& timesteps) {
  for (size_t i = 0; i + 1 < a.size(); ++i) {
    if (a[i] == "--timesteps") a[i + 1] = timesteps;
  }
  return a;
}

// 40000 timesteps are 5 iterations of 8 episodes of 1000 steps (HalfCheetah never ends early), 64000 are 8.
TEST_F(TrainCli, ResumedWithALargerBudgetTrainsOnAsIfGivenItFromTheStart) {
  const fs::path full = Dir("full"), extended = Dir("extended");
  ASSERT_EQ(Wait(Spawn(With(kTrain, {"--out", full.string()}))), 0);
  ASSERT_EQ(Wait(Spawn(With(WithTimesteps(kTrain, "40000"), {"--out", extended.string()}))), 0);
  ASSERT_EQ(TrainingColumns(extended).size(), 6u);  // the header and 5 iterations
  // A finished run given no larger budget stays as it is.
  const std::string before = sges_test::ReadFile(extended / "progress.csv");
  ASSERT_EQ(Wait(Spawn({"train", "--resume", extended.string(), "--timesteps", "16000", "--quiet"})), 0);
  EXPECT_EQ(sges_test::ReadFile(extended / "progress.csv"), before);
  ASSERT_EQ(Wait(Spawn({"train", "--resume", extended.string(), "--timesteps", "64000", "--quiet"})), 0);
  EXPECT_EQ(sges_test::ReadFile(extended / "policy.json"), sges_test::ReadFile(full / "policy.json"));
  EXPECT_EQ(TrainingColumns(extended), TrainingColumns(full));
  // Evaluations: the same at iterations 4 and 8; the extended run also evaluated at its first end (5).
  std::istringstream a(Progress(extended)), b(Progress(full));
  for (std::string la, lb; std::getline(a, la) && std::getline(b, lb);) {
    if (la.rfind("5,", 0) != 0) {
      EXPECT_EQ(la, lb);
    }
  }
  // The new budget is the run's: a plain --resume finds it complete.
  EXPECT_NE(sges_test::ReadFile(extended / "config.json").find("\"timesteps\": 64000"), std::string::npos);
  const std::string after = sges_test::ReadFile(extended / "progress.csv");
  ASSERT_EQ(Wait(Spawn({"train", "--resume", extended.string(), "--quiet"})), 0);
  EXPECT_EQ(sges_test::ReadFile(extended / "progress.csv"), after);
}

TEST_F(TrainCli, BadInputExitsTwo) {
  EXPECT_EQ(Wait(Spawn({"train", "--env", "Cartpole-v0", "--quiet"})), 2);
  EXPECT_EQ(Wait(Spawn({"train", "--env", "Swimmer-v2", "--threads", "0", "--quiet"})), 2);
  EXPECT_EQ(Wait(Spawn({"train", "--env", "Swimmer-v2", "--threads", "5000", "--quiet"})), 2);
  EXPECT_EQ(Wait(Spawn({"train", "--env", "Swimmer-v2", "--seed", "-1", "--quiet"})), 2);
  EXPECT_EQ(Wait(Spawn({"train", "--resume", Dir("empty").string(), "--quiet"})), 2);
  // A refused option leaves no (empty) run directory behind.
  const fs::path refused = Dir("refused");
  EXPECT_EQ(Wait(Spawn({"train", "--env", "Swimmer-v2", "--lr", "-1", "--quiet", "--out", refused.string()})),
            2);
  EXPECT_FALSE(fs::exists(refused));
  // A missing and a malformed model file.
  const fs::path models = Dir("models");
  fs::create_directories(models);
  std::ofstream(models / "swimmer.xml") << "<mujoco><worldbody><body></mujoco>";
  EXPECT_EQ(
      Wait(Spawn({"train", "--env", "Swimmer-v2", "--quiet", "--out", Dir("m1").string()}, models.string())),
      2);
  EXPECT_EQ(Wait(Spawn({"eval", "--policy", (models / "nope.json").string()})), 2);
}

// sges run through the shell, with the model directory of the sources; prelude runs in that shell first.
sges_test::Outcome Sges(const std::string& args, const std::string& prelude = "") {
  setenv("SGES_MODEL_DIR", SGES_MODEL_DIR_SOURCE, 1);
  return sges_test::Sges(args, prelude);
}

TEST_F(TrainCli, BadBudgetsAndFlagsExitTwoNamingThem) {
  const fs::path dir = Dir("budgets");
  const std::string base = "train --env Swimmer-v2 --seed 1 --quiet --out " + dir.string();
  struct Case {
    std::string flags;
    std::string expected;
  };
  // A cast of inf or 1e30 to int64 was undefined, and the message showed the wrapped value.
  for (const Case& c : std::vector<Case>{
           {"--timesteps inf", "--timesteps: TrainerOptions: max_timesteps = inf must be an integer from"},
           {"--timesteps 1e30", "--timesteps: TrainerOptions: max_timesteps = 1e+30 must be an integer from"},
           {"--timesteps -5", "--timesteps: TrainerOptions: max_timesteps = -5 must be >= 0"},
           {"--timesteps 0 --iterations 0",
            "--timesteps: TrainerOptions: max_timesteps = 0 needs a max_iterations when it is 0"},
           {"--iterations -1", "--iterations: TrainerOptions: max_iterations = -1 must be >= 0"},
           {"--eval-every 0", "--eval-every: TrainerOptions: eval_every = 0 must be >= 1"},
           {"--eval-episodes -1", "--eval-episodes: TrainerOptions: eval_episodes = -1 must be >= 0"},
           {"--episode-steps -1", "--episode-steps: TrainerOptions: episode_steps = -1 must be >= 0"},
           // options the algorithm does not use are checked all the same
           {"--algo es --alpha-max inf", "--alpha-max: AlphaRuleOptions: alpha_max = inf must be in (0, 1)"},
           {"--algo cmaes --lr nan", "--lr: StepOptions: learning_rate = nan must be a finite number > 0"},
           {"--algo bogus", "--algo: bogus not in {sges,es,ars,ges,asebo,cmaes,sep-cmaes}"}}) {
    SCOPED_TRACE(c.flags);
    const sges_test::Outcome o = Sges(base + " " + c.flags);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find(c.expected), std::string::npos) << o.output;
    EXPECT_FALSE(fs::exists(dir));
  }
  // --resume DIR --out OTHER resumed DIR, and --force was ignored, without a word.
  const fs::path resumable = Dir("resumable");
  fs::create_directories(resumable);
  std::ofstream(resumable / "config.json") << R"({"command": "train", "options": {"env": "Swimmer-v2"}})";
  sges_test::Outcome o = Sges("train --resume " + resumable.string() + " --out " + dir.string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--out excludes --resume"));
  o = Sges("train --resume " + resumable.string() + " --force");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--force excludes --resume"));
  const fs::path config = dir.parent_path() / "huge.json";
  std::ofstream(config) << R"({"command": "train", "options": {"env": "Swimmer-v2", "timesteps": 1e30}})";
  o = Sges("train --config " + config.string() + " --seed 1 --quiet --out " + dir.string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "--timesteps: TrainerOptions: max_timesteps = 1e+30 must be an integer from"));
  const sges_test::Outcome help = Sges("train --help");
  EXPECT_NE(
      help.output.find("ars (ARS V2-t: Gaussian directions, plain SGD, a reset per rollout), ges, asebo, "
                       "cmaes or sep-cmaes"),
      std::string::npos)
      << help.output;
}

// A config value that only the library refuses (a field sges train passes on without a check of its own)
// names the file too, as one its own checks refuse does; the same value on the command line names none.
TEST_F(TrainCli, LibraryRefusalOfAConfigValueNamesTheFile) {
  const fs::path dir = Dir("library");
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  struct Case {
    std::string options;
    std::string expected;
  };
  int i = 0;
  for (const Case& c : std::vector<Case>{
           {R"("lr": -1)", "--lr: StepOptions: learning_rate = -1 must be a finite number > 0"},
           {R"("sigma": "nan")", "--sigma: sigma = nan must be a finite number > 0"},
           {R"("pop": 2, "elite": 3)",
            "--elite: GradientEsOptions: num_elite = 3 must be in [0, num_directions = 2]"},
           {R"("momentum": 1)", "--momentum: StepOptions: momentum = 1 must be in [0, 1)"},
           {R"("k": 4, "warmup": 1)", "--warmup: SelfGuidedOptions: warmup = 1 must be >= subspace_dim = 4"},
           {R"("alpha-max": 1)", "--alpha-max: AlphaRuleOptions: alpha_max = 1 must be in (0, 1)"},
           {R"("algo": "bogus")", "--algo: bogus not in {sges,es,ars,ges,asebo,cmaes,sep-cmaes}"},
           {R"("algo": "asebo", "warmup": 0)", "--warmup: warmup = 0 must be >= 1"},
           {R"("algo": "cmaes", "sigma": -2)", "--sigma: sigma = -2 must be a finite number > 0"},
           {R"("env": "Bogus-v2")", "--env: MakeEnvironment: unknown environment 'Bogus-v2'"}}) {
    SCOPED_TRACE(c.options);
    const std::string file = (dir / ("lib" + std::to_string(i++) + ".json")).string();
    const bool env = c.options.find(R"("env")") != std::string::npos;
    std::ofstream(file) << R"({"command": "train", "options": {)" << (env ? "" : R"("env": "Swimmer-v2", )")
                        << R"("seed": 1, "quiet": true, "out": ")" << out.string() << R"(", )" << c.options
                        << "}}";
    const sges_test::Outcome o = Sges("train --config " + file);
    EXPECT_EQ(o.status, 2) << o.output;
    EXPECT_NE(o.output.find("sges: --config: '" + file + "': " + c.expected), std::string::npos) << o.output;
    EXPECT_FALSE(fs::exists(out));
  }
  const std::string file = (dir / "lib0.json").string();
  sges_test::Outcome o = Sges("train --config " + file + " --lr -2");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "sges: --lr: StepOptions: learning_rate = -2 must be a finite number > 0"));
  EXPECT_EQ(o.output.find(file), std::string::npos) << o.output;
  // The config.json that --resume reads, edited after a short run.
  o = Sges(
      "train --env Swimmer-v2 --seed 1 --iterations 1 --pop 2 --elite 2 --eval-episodes 0 --quiet --out " +
      out.string());
  ASSERT_EQ(o.status, 0) << o.output;
  nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(out / "config.json"));
  config["options"]["sigma"] = -0.5;
  std::ofstream(out / "config.json") << config.dump(2);
  o = Sges("train --resume " + out.string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "sges: --resume: '" + (out / "config.json").string() +
                                               "': --sigma: sigma = -0.5 must be a finite number > 0"));
}

// A run killed before it reached its budget, resumed with a budget it has already passed: refused (as sges
// run refuses it), and nothing is written; it was said to be "already complete".
TEST_F(TrainCli, UnfinishedRunResumedBelowWhatItHasDoneIsRefused) {
  const fs::path killed = Dir("killed_small");
  const pid_t pid = Spawn(With(kTrain, {"--out", killed.string()}));
  SignalAfterCheckpoint(pid, killed, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  const std::string progress = sges_test::ReadFile(killed / "progress.csv");
  const std::string config = sges_test::ReadFile(killed / "config.json");
  sges_test::Outcome o = Sges("train --resume " + killed.string() + " --timesteps 8000 --quiet");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--timesteps: 8000 is not above the "));
  EXPECT_NE(o.output.find(" timesteps that the unfinished run in " + killed.string() +
                          " has already done; nothing was done"),
            std::string::npos)
      << o.output;
  o = Sges("train --resume " + killed.string() + " --iterations 1 --quiet");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--iterations: 1 is not above the "));
  EXPECT_EQ(sges_test::ReadFile(killed / "progress.csv"), progress);
  EXPECT_EQ(sges_test::ReadFile(killed / "config.json"), config);
}

// --cmaes-max-cond ends a CMA-ES training once C's condition number passes it, says so, and a resume finds
// the run complete; 0 never stops. (sep-CMA-ES on Swimmer, 100-step episodes: a limit of 3 stopped after 8
// of 30 iterations when measured.) A config.json from before the flag resumes with its default.
TEST_F(TrainCli, CmaesConditionLimitEndsTheTraining) {
  const fs::path limited = Dir("max_cond"), unlimited = Dir("max_cond_0"), old = Dir("max_cond_old");
  const std::string base =
      "train --env Swimmer-v2 --algo sep-cmaes --preset none --seed 1 --timesteps 0 "
      "--episode-steps 100 --eval-episodes 0 --quiet";
  sges_test::Outcome o = Sges(base + " --iterations 30 --cmaes-max-cond 3 --out " + limited.string());
  ASSERT_EQ(o.status, 0) << o.output;
  const auto rows = [](const fs::path& dir) {
    const std::string p = sges_test::ReadFile(dir / "progress.csv");
    return static_cast<int>(std::count(p.begin(), p.end(), '\n')) - 1;  // without the header
  };
  const int done = rows(limited);
  EXPECT_GT(done, 1);
  EXPECT_LT(done, 30);
  const std::string reason = "SepCmaes: condition number of C ";
  EXPECT_NE(o.output.find("sges train: stopped before the budget: " + reason), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("> max_condition 3 at iteration " + std::to_string(done)), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("iterations=" + std::to_string(done) + " "), std::string::npos) << o.output;
  EXPECT_NE(sges_test::ReadFile(limited / "config.json").find("\"cmaes-max-cond\": 3.0"), std::string::npos);
  const std::string progress = sges_test::ReadFile(limited / "progress.csv");
  o = Sges("train --resume " + limited.string() + " --iterations 40 --quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("is already complete"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(std::to_string(done) + " iterations): " + reason), std::string::npos) << o.output;
  EXPECT_EQ(sges_test::ReadFile(limited / "progress.csv"), progress);
  ASSERT_EQ(Sges(base + " --iterations 30 --cmaes-max-cond 0 --out " + unlimited.string()).status, 0);
  EXPECT_EQ(rows(unlimited), 30);
  // Recorded before the flag existed: neither the config nor the checkpoint has the key, which reads as the
  // default (1e14).
  ASSERT_EQ(Sges(base + " --iterations 2 --out " + old.string()).status, 0);
  nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(old / "config.json"));
  ASSERT_EQ(config["options"]["cmaes-max-cond"], 1e14);
  config["options"].erase("cmaes-max-cond");
  std::ofstream(old / "config.json", std::ios::trunc) << config.dump(2) << "\n";
  const std::string checkpoint = (old / "checkpoint.ckpt").string();
  nlohmann::json state = sges::ReadCheckpoint(checkpoint);
  ASSERT_EQ(state["options"].erase("cmaes-max-cond"), 1u);
  sges::WriteCheckpoint(checkpoint, state);
  o = Sges("train --resume " + old.string() + " --iterations 3 --quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(rows(old), 3);
}

// The algorithms' own settings that sges run has (Guided ES's a, ASEBO's ratio, CMA-ES's population, the step
// rule, ...) reach the strategy, are recorded, and a run recorded before they existed still resumes.
TEST_F(TrainCli, AlgorithmSettingsReachTheStrategy) {
  const std::string base =
      "train --env Swimmer-v2 --preset none --seed 1 --timesteps 0 --episode-steps 100 --eval-episodes 0 "
      "--quiet ";  // --preset none: P = 8, k = 4, warm-up 8
  const auto last_row = [](const fs::path& dir) {
    std::istringstream in(Progress(dir));
    std::string line, last;
    while (std::getline(in, line)) last = line;
    return last;
  };
  const auto episodes = [&](const fs::path& dir) {
    const std::string row = last_row(dir);  // iteration,timesteps,episodes,...
    const std::size_t a = row.find(',') + 1, b = row.find(',', a) + 1;
    return std::stoi(row.substr(b, row.find(',', b) - b));
  };
  // Each pair: the default and a setting of the same algorithm; after the 8 warm-up iterations they differ.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--algo ges", "--ges-isotropic-weight 0.2"},
      {"--algo asebo", "--asebo-ratio out-over-in"},
      {"--algo sges", "--step adam"},
      {"--algo sges", "--pair-resets independent"},
      {"--algo sges", "--mixing blend"},
      {"--algo cmaes", "--eigen-gap 1"}};
  for (const auto& [algo, setting] : cases) {
    SCOPED_TRACE(algo + " " + setting);
    const fs::path plain = Dir("settings_plain"), set = Dir("settings_set");
    ASSERT_EQ(Sges(base + algo + " --iterations 10 --out " + plain.string()).status, 0);
    ASSERT_EQ(Sges(base + algo + " " + setting + " --iterations 10 --out " + set.string()).status, 0);
    EXPECT_NE(last_row(plain), last_row(set));
    const nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(set / "config.json"));
    const std::string flag = setting.substr(2, setting.find(' ') - 2);
    const std::string value = setting.substr(setting.find(' ') + 1);
    const nlohmann::json& recorded = config.at("options").at(flag);
    EXPECT_EQ(recorded.is_string() ? recorded.get<std::string>() : recorded.dump(),
              value == "1" ? "1.0" : value);
  }
  // CMA-ES's population is lambda candidates per iteration (2 P = 16 by default).
  const fs::path pop = Dir("settings_pop");
  ASSERT_EQ(Sges(base + "--algo cmaes --cmaes-pop 10 --iterations 2 --out " + pop.string()).status, 0);
  EXPECT_EQ(episodes(pop), 2 * 10);
  // A run recorded before these flags existed: neither its config nor its checkpoint has them.
  const fs::path old = Dir("settings_old");
  ASSERT_EQ(Sges(base + "--algo ges --iterations 2 --out " + old.string()).status, 0);
  const std::vector<std::string> added = {"step",
                                          "ges-isotropic-weight",
                                          "asebo-threshold",
                                          "asebo-min-components",
                                          "asebo-ratio",
                                          "asebo-complement",
                                          "asebo-isotropic-weight0",
                                          "asebo-truncation",
                                          "lambda",
                                          "eigen-gap",
                                          "cmaes-threads",
                                          "noise-table",
                                          "feedback-lag",
                                          "empty-group",
                                          "pair-resets",
                                          "mixing"};
  nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(old / "config.json"));
  const std::string checkpoint = (old / "checkpoint.ckpt").string();
  nlohmann::json state = sges::ReadCheckpoint(checkpoint);
  for (const std::string& key : added) {  // those of them that a Guided ES run records
    EXPECT_EQ(config["options"].erase(key), state["options"].erase(key)) << key;
  }
  EXPECT_FALSE(config["options"].contains("ges-isotropic-weight"));
  std::ofstream(old / "config.json", std::ios::trunc) << config.dump(2) << "\n";
  sges::WriteCheckpoint(checkpoint, state);
  sges_test::Outcome o = Sges("train --resume " + old.string() + " --iterations 3 --quiet");
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(episodes(old), 3 * 16);
  // A setting other than the one recorded is another run.
  o = Sges("train --resume " + old.string() + " --iterations 4 --ges-alpha 0.3 --quiet");
  EXPECT_EQ(o.status, 2) << o.output;
  // A checkpoint error, not an option's: the message starts with the checkpoint's path.
  EXPECT_NE(o.output.find("sges: " + checkpoint + ": the checkpoint belongs to another run"),
            std::string::npos)
      << o.output;
  EXPECT_EQ(o.output.find("invalid option"), std::string::npos) << o.output;
  // CMA-ES's thread count is not part of a run's identity: the results do not depend on it.
  o = Sges("train --resume " + old.string() + " --iterations 4 --cmaes-threads 2 --quiet");
  EXPECT_EQ(o.status, 0) << o.output;
}

// --feedback-lag, --algo ars and --preset authors-code set what they say, and change the run.
TEST_F(TrainCli, TheAuthorsCodesChoicesAndArsReachTheRun) {
  const std::string base =
      "train --env Swimmer-v2 --seed 1 --timesteps 0 --episode-steps 100 --eval-episodes 0 --quiet ";
  const auto config_of = [](const fs::path& dir) {
    return nlohmann::json::parse(sges_test::ReadFile(dir / "config.json"));
  };
  const auto rows = [](const fs::path& dir) {
    std::istringstream in(Progress(dir));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
      lines.push_back(line.substr(0, line.rfind(',', line.rfind(',') - 1)));
    return lines;  // without the timing columns
  };
  // The lag first shows at iteration Tw + 1 = 9 (--preset none: Tw = 8), which it draws in the full space.
  const fs::path plain = Dir("lag_plain"), lag = Dir("lag_on");
  ASSERT_EQ(Sges(base + "--preset none --iterations 12 --out " + plain.string()).status, 0);
  ASSERT_EQ(Sges(base + "--preset none --iterations 12 --feedback-lag --out " + lag.string()).status, 0);
  EXPECT_EQ(config_of(lag)["options"]["feedback-lag"], true);
  EXPECT_EQ(config_of(plain)["options"]["feedback-lag"], false);
  const std::vector<std::string> a = rows(plain), b = rows(lag);
  ASSERT_EQ(a.size(), 13u);
  ASSERT_EQ(b.size(), 13u);
  for (int i = 1; i <= 8; ++i) EXPECT_EQ(a[i], b[i]) << "iteration " << i;
  EXPECT_NE(a[9], b[9]);
  // ars: Vanilla ES with Gaussian directions, plain SGD and a reset per rollout.
  const fs::path ars = Dir("ars"), es = Dir("ars_es");
  ASSERT_EQ(Sges(base + "--algo ars --iterations 3 --out " + ars.string()).status, 0);
  ASSERT_EQ(Sges(base + "--algo es --iterations 3 --out " + es.string()).status, 0);
  const nlohmann::json c = config_of(ars);
  EXPECT_EQ(c["options"]["algo"], "ars");
  EXPECT_EQ(c["options"]["step"], "sgd");
  EXPECT_EQ(c["options"]["pair-resets"], "independent");
  EXPECT_EQ(c["options"]["normalization"], "gaussian");
  EXPECT_EQ(config_of(es)["options"]["normalization"], "exact-norm");
  EXPECT_NE(rows(ars)[3], rows(es)[3]);
  // authors-code: the three choices, and on Swimmer the blended directions.
  const fs::path authors = Dir("authors");
  ASSERT_EQ(Sges(base + "--preset authors-code --iterations 2 --out " + authors.string()).status, 0);
  const nlohmann::json o = config_of(authors)["options"];
  EXPECT_EQ(o["preset"], "authors-code");
  EXPECT_EQ(o["feedback-lag"], true);
  EXPECT_EQ(o["empty-group"], "skip");
  EXPECT_EQ(o["pair-resets"], "independent");
  EXPECT_EQ(o["mixing"], "blend");
  EXPECT_EQ(config_of(authors)["options"]["normalization"], "exact-norm");
  // A flag still overrides the preset's choice.
  const fs::path off = Dir("authors_off");
  ASSERT_EQ(
      Sges(base + "--preset authors-code --no-feedback-lag --iterations 2 --out " + off.string()).status, 0);
  EXPECT_EQ(config_of(off)["options"]["feedback-lag"], false);
  // Values outside the choices are usage errors naming the flag.
  const sges_test::Outcome bad =
      Sges(base + "--empty-group ignore --iterations 2 --out " + Dir("bad").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.output.find("--empty-group"), std::string::npos) << bad.output;
}

// The checkpoint holds the trainer's state and not the progress rows; progress.csv holds them. A resume drops
// the rows a killed run wrote after its checkpoint, and one from a checkpoint that still carries its rows
// (as earlier versions wrote) goes on as well.
TEST_F(TrainCli, TheCheckpointHoldsNoRowsAndProgressCsvIsContinued) {
  const std::string base =
      "train --env Swimmer-v2 --preset none --seed 4 --timesteps 0 --episode-steps 50 --eval-every 3 "
      "--eval-episodes 2 --quiet --checkpoint-every 4 ";
  const fs::path whole = Dir("rows_whole"), part = Dir("rows_part");
  ASSERT_EQ(Sges(base + "--iterations 12 --out " + whole.string()).status, 0);
  const nlohmann::json state = sges::ReadCheckpoint((whole / "checkpoint.ckpt").string());
  EXPECT_FALSE(state.contains("progress"));
  const auto without_timing = [](const fs::path& dir) {
    std::istringstream in(Progress(dir));
    std::string out;
    for (std::string line; std::getline(in, line);)
      out += line.substr(0, line.rfind(',', line.rfind(',') - 1)) + "\n";
    return out;
  };
  // A run stopped at iteration 8 (its checkpoint) that went on writing rows 9 and 10 before it was killed.
  ASSERT_EQ(Sges(base + "--iterations 8 --out " + part.string()).status, 0);
  {
    std::istringstream in(Progress(whole));
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::ofstream out(part / "progress.csv", std::ios::app);
    out << lines[9] << "\n" << lines[10].substr(0, 12);  // row 9 and half of row 10
  }
  ASSERT_EQ(Sges("train --resume " + part.string() + " --iterations 12 --quiet").status, 0);
  // Row 8 differs only by the evaluation the shorter run made at its end.
  std::string expected = without_timing(whole), got = without_timing(part);
  std::istringstream e(expected), g(got);
  std::string le, lg;
  int row = -1;
  while (std::getline(e, le) && std::getline(g, lg)) {
    ++row;
    if (row != 8) {
      EXPECT_EQ(le, lg) << "row " << row;
    }
  }
  EXPECT_EQ(row, 12);
  EXPECT_FALSE(std::getline(g, lg)) << "an extra row: " << lg;
}

// progress.csv has its header from the moment it is created: a run killed during its first iteration (here
// 2 x 100 episodes of 1000 steps) left an empty file.
TEST_F(TrainCli, ProgressHeaderIsWrittenBeforeTheFirstIteration) {
  const fs::path dir = Dir("header");
  const pid_t pid = Spawn({"train", "--env", "HalfCheetah-v2", "--seed", "1", "--pop", "100", "--elite",
                           "100", "--quiet", "--out", dir.string()});
  const fs::path csv = dir / "progress.csv";
  for (int i = 0; i < 30000 && !fs::exists(csv); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  for (int i = 0; i < 2000 && fs::exists(csv) && fs::file_size(csv) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  const std::string text = sges_test::ReadFile(csv);
  EXPECT_EQ(text.substr(0, 30), "iteration,timesteps,episodes,t") << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;  // the header, and no row yet
}

// A training that ends on its iteration cap before its --timesteps says so (a larger --timesteps given on
// --resume would otherwise seem ignored); one that ends on its timesteps does not.
TEST_F(TrainCli, StoppingAtTheIterationCapBeforeTheTimestepsIsSaid) {
  const fs::path dir = Dir("iteration_cap");
  // Swimmer: 2 directions, 2 episodes of 1000 steps each, 4000 timesteps per iteration.
  const std::string train = "train --env Swimmer-v2 --seed 1 --pop 2 --elite 2 --eval-episodes 0 --quiet";
  sges_test::Outcome o = Sges(train + " --iterations 2 --timesteps 100000 --out " + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(
      o.output.find("sges train: stopped at the iteration cap (--iterations 2) after 8000 of the 100000 "
                    "timesteps of --timesteps"),
      std::string::npos)
      << o.output;
  o = Sges(train + " --iterations 20 --timesteps 8000 --force --out " + dir.string());
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("iterations=2 timesteps=8000"), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("iteration cap"), std::string::npos) << o.output;
}

// A write to progress.csv that fails (here past a file size limit of 4 KiB: 8 blocks of 512 bytes in
// /bin/sh's ulimit, as on a full disk) ends the run with status 1 naming the file; it went on with the rows
// lost, and failed only at its final checkpoint.
TEST_F(TrainCli, AFailedProgressWriteEndsTheRunNamingTheFile) {
  const fs::path dir = Dir("file_size_limit");
  // 150 rows of about 85 bytes pass 4 KiB (and the 8 KiB of a bash /bin/sh, which counts 1 KiB blocks);
  // config.json (under 1 KiB) and the header fit, and no checkpoint or policy is due before the end.
  const sges_test::Outcome o = Sges(
      "train --env Swimmer-v2 --seed 1 --iterations 150 --episode-steps 50 --save-every 1000 "
      "--checkpoint-every 0 --eval-episodes 0 --threads 1 --quiet --out " +
          dir.string(),
      "ulimit -f 8; trap '' XFSZ;");
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("cannot write '" + (dir / "progress.csv").string() + "'"), std::string::npos)
      << o.output;
}

// A policy file that is well-formed JSON but not a usable policy is named, with the field at fault; a filter
// std of 0 or below (the trainer writes >= 1e-7, or null for an input that never varied) is refused.
TEST_F(TrainCli, EvalRefusesABadPolicyNamingTheFileAndField) {
  const fs::path dir = Dir("policies");
  fs::create_directories(dir);
  nlohmann::json good = {
      {"format", "sges-policy"},
      {"version", 1},
      {"env", "Swimmer-v2"},
      {"observation_size", 8},
      {"action_size", 2},
      {"weights", std::vector<double>(16, 0.0)},
      {"filter", {{"mean", std::vector<double>(8, 0.0)}, {"std", std::vector<double>(8, 1.0)}}}};
  good["filter"]["std"][2] = nullptr;
  auto write = [&](const std::string& name, const nlohmann::json& doc) {
    std::ofstream(dir / name) << doc.dump();
    return (dir / name).string();
  };
  sges_test::Outcome o = Sges("eval --episodes 1 --policy " + write("good.json", good));
  EXPECT_EQ(o.status, 0) << o.output;
  struct Case {
    std::string name;
    std::function<void(nlohmann::json*)> change;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {"nofilter.json", [](nlohmann::json* d) { d->erase("filter"); }, "key 'filter' not found"},
           {"zero.json", [](nlohmann::json* d) { (*d)["filter"]["std"][3] = 0.0; },
            "filter: std[3] = 0 must be > 0 (or null for an input that never varied)"},
           {"negative.json", [](nlohmann::json* d) { (*d)["filter"]["std"][0] = -1.0; },
            "filter: std[0] = -1 must be > 0"},
           {"sizes.json",
            [](nlohmann::json* d) {
              (*d)["observation_size"] = 4;
              (*d)["weights"] = std::vector<double>(8, 0.0);
              (*d)["filter"] = {{"mean", std::vector<double>(4, 0.0)}, {"std", std::vector<double>(4, 1.0)}};
            },
            "its sizes 4 x 2 are not those of Swimmer-v2 (8 x 2)"},
           {"env.json", [](nlohmann::json* d) { (*d)["env"] = "Pong-v0"; }, "unknown environment 'Pong-v0'"},
           // A run's config.json, or any other JSON, given for its policy.json: the message was nlohmann's
           // "[json.exception.out_of_range.403] key 'format' not found".
           {"config.json",
            [](nlohmann::json* d) {
              *d = {{"command", "train"}, {"options", {}}};
            },
            "not an sges policy (no \"format\": \"sges-policy\"; sges train writes one as policy.json)"},
           {"array.json",
            [](nlohmann::json* d) {
              *d = {1, 2};
            },
            "not an sges policy"}}) {
    SCOPED_TRACE(c.name);
    nlohmann::json doc = good;
    c.change(&doc);
    const std::string path = write(c.name, doc);
    o = Sges("eval --episodes 1 --policy " + path);
    EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--policy: '" + path + "' is not a usable policy: "));
    EXPECT_NE(o.output.find(c.expected), std::string::npos) << o.output;
  }
  // A directory read as an empty file: "is not valid JSON (... unexpected end of input ...)".
  o = Sges("eval --episodes 1 --policy " + dir.string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--policy: cannot read '" + dir.string() + "': Is a directory"));
}

// An MLP policy (--hidden, --hidden2) trains, is recorded in config.json and policy.json, resumes after kill
// -9 bit-identically, and sges eval replays its policy.json; a second layer without a first is refused.
TEST_F(TrainCli, AnMlpPolicyTrainsResumesBitIdenticallyAndEvaluates) {
  const fs::path full = Dir("mlp-full"), killed = Dir("mlp-killed");
  const std::vector<std::string> mlp = With(kTrain, {"--hidden", "16", "--hidden2", "8"});
  ASSERT_EQ(Wait(Spawn(With(mlp, {"--out", full.string()}))), 0);
  const nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(full / "config.json"));
  EXPECT_EQ(config.at("options").at("hidden"), 16) << config.dump();
  EXPECT_EQ(config.at("options").at("hidden2"), 8) << config.dump();
  const nlohmann::json policy = nlohmann::json::parse(sges_test::ReadFile(full / "policy.json"));
  EXPECT_EQ(policy.at("hidden"), (std::vector<int>{16, 8}));
  // HalfCheetah-v2: 17 observations, 6 actions.
  EXPECT_EQ(policy.at("weights").size(), (16u * 17 + 16) + (8 * 16 + 8) + (6 * 8 + 6));
  pid_t pid = Spawn(With(mlp, {"--out", killed.string()}));
  SignalAfterCheckpoint(pid, killed, SIGKILL);
  EXPECT_EQ(Wait(pid), 128 + SIGKILL);
  ASSERT_EQ(Wait(Spawn({"train", "--resume", killed.string(), "--quiet"})), 0);
  EXPECT_EQ(Progress(killed), Progress(full));
  EXPECT_EQ(sges_test::ReadFile(killed / "policy.json"), sges_test::ReadFile(full / "policy.json"));
  // The MLP learned something other than the linear run's policy: its rows differ.
  const fs::path linear = Dir("mlp-linear");
  ASSERT_EQ(Wait(Spawn(With(kTrain, {"--out", linear.string()}))), 0);
  EXPECT_NE(Progress(linear), Progress(full));
  sges_test::Outcome o = Sges("eval --episodes 2 --policy " + (full / "policy.json").string());
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("sges eval: env=HalfCheetah-v2 episodes=2 mean="), std::string::npos) << o.output;
  o = Sges("train --env HalfCheetah-v2 --hidden2 8 --iterations 1 --out " + Dir("mlp-bad").string());
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("hidden2 = 8 needs a first hidden layer (hidden > 0)"), std::string::npos)
      << o.output;
}

}  // namespace
