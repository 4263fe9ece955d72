// Interrupted runs resume bit-identically; bad resumes are refused with status 2.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/cli_support.h"
#include "dead_pid.h"
#include "scratch_dir.h"
#include "sges/checkpoint.h"

namespace {

namespace fs = std::filesystem;

fs::path Dir(const std::string& name) { return sges_test::EmptyScratchDir("sges_resume", name); }

pid_t Spawn(const std::vector<std::string>& args) { return sges_test::SpawnSges(args); }
using sges_test::Wait;

int Sges(const std::vector<std::string>& args) { return Wait(Spawn(args)); }

// The history without its seconds column.
std::string History(const fs::path& dir) {
  std::ifstream in(dir / "history.csv");
  std::ostringstream out;
  for (std::string line; std::getline(in, line);) out << line.substr(0, line.rfind(',')) << '\n';
  return out.str();
}

// 6000 iterations, a checkpoint every 200, and a progress report on stderr after every iteration.
const std::vector<std::string> kRun = {"run",       "--algo",     "sges", "--func",
                                       "rastrigin", "--dim",      "100",  "--budget",
                                       "600000",    "--seed",     "9",    "--checkpoint-every",
                                       "200",       "--progress", "1"};

std::vector<std::string> With(std::vector<std::string> a, const std::vector<std::string>& more) {
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// A run whose stderr, where it reports every iteration, is a pipe read by the test: while the test does
// not read, the run can go on only until the pipe is full, and then waits in its next report.
struct ReportingRun {
  pid_t pid = -1;
  int reports = -1;  // the read end of the pipe
};

ReportingRun SpawnReporting(const std::vector<std::string>& args) {
  ReportingRun run;
  int fds[2];
  EXPECT_EQ(pipe2(fds, O_CLOEXEC), 0);
  std::string bin = SGES_CLI_PATH;
  std::vector<std::string> a = args;
  std::vector<char*> argv{bin.data()};
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
  EXPECT_EQ(posix_spawn(&run.pid, bin.c_str(), &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  run.reports = fds[0];
  return run;
}

// Reads the run's reports until the one of the given iteration; returns false if the run ended before.
bool ReadReportsUntil(int fd, int iteration) {
  const std::string wanted =
      "iter " + std::string(6 - std::to_string(iteration).size(), ' ') + std::to_string(iteration) + " ";
  std::string text;
  char buf[4096];
  for (;;) {
    const ssize_t got = read(fd, buf, sizeof(buf));
    if (got <= 0) return false;
    text.append(buf, static_cast<size_t>(got));
    if (text.find("\n" + wanted) != std::string::npos || text.rfind(wanted, 0) == 0) return true;
    text.erase(0, text.size() > 200 ? text.size() - 200 : 0);  // keep what a split line needs
  }
}

// Reads and drops the reports until the run closes its end.
void DrainReports(int fd) {
  char buf[4096];
  while (read(fd, buf, sizeof(buf)) > 0) {
  }
}

// Signals the run once it is past its first checkpoint (iteration 200, written before the report of
// iteration 201 is printed), at a point where it cannot have finished: the test stops reading there, so
// the run goes on for at most a pipe's capacity of reports, and the 5799 reports it still has to make, of
// over 50 bytes each, are more than the pipe holds. For SIGINT the reports are then read again, so that the
// run can reach the end of its iteration, checkpoint and exit.
void SignalAfterFirstCheckpoint(const ReportingRun& run, const fs::path& dir, int sig) {
  ASSERT_TRUE(ReadReportsUntil(run.reports, 201)) << "the run ended before iteration 201";
  // Written in the background: it lands soon after, while the run goes on until the pipe is full.
  for (int i = 0; i < 3000 && !fs::exists(dir / "checkpoint.ckpt"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(dir / "checkpoint.ckpt"));
  const int capacity = fcntl(run.reports, F_GETPIPE_SZ);
  ASSERT_GT(capacity, 0);
  ASSERT_LT(capacity, (6000 - 201) * 50) << "the run could finish within the pipe's capacity";
  ASSERT_EQ(kill(run.pid, sig), 0);
  if (sig != SIGKILL) DrainReports(run.reports);
  close(run.reports);
}

// Runs kRun to its end in full, and in interrupted until sig ends it after its first checkpoint.
void RunWholeAndInterrupted(const fs::path& full, const fs::path& interrupted, int sig) {
  ASSERT_EQ(Sges(With(kRun, {"--out", full.string()})), 0);
  const ReportingRun run = SpawnReporting(With(kRun, {"--out", interrupted.string()}));
  SignalAfterFirstCheckpoint(run, interrupted, sig);
  EXPECT_EQ(Wait(run.pid), 128 + sig);
}

TEST(Resume, KilledRunResumesBitIdentically) {
  const fs::path full = Dir("full"), killed = Dir("killed");
  ASSERT_NO_FATAL_FAILURE(RunWholeAndInterrupted(full, killed, SIGKILL));
  ASSERT_EQ(Sges({"run", "--resume", killed.string(), "--threads", "2"}), 0);
  EXPECT_EQ(History(killed), History(full));
}

// With a checkpoint after every iteration, written in the background as fast as the disk allows, a run
// killed at random points resumes to the history of an uninterrupted run: a checkpoint on disk is always one
// whole state, and history.csv holds at least its rows.
TEST(Resume, RunKilledAtRandomPointsWithACheckpointEveryIterationResumesBitIdentically) {
  std::vector<std::string> every = kRun;
  *(std::find(every.begin(), every.end(), "--checkpoint-every") + 1) = "1";
  const fs::path full = Dir("full_every"), killed = Dir("killed_every");
  ASSERT_EQ(Sges(With(every, {"--out", full.string()})), 0);
  std::mt19937 random(std::random_device{}());
  std::int64_t resumed_from = 0;
  for (int kill = 0; kill < 2; ++kill) {
    // The first kill in the first half, the second after it: each leaves more done.
    const int at = static_cast<int>(resumed_from) + 50 + static_cast<int>(random() % 2000);
    SCOPED_TRACE("killed after the report of iteration " + std::to_string(at));
    const ReportingRun run = SpawnReporting(
        kill == 0 ? With(every, {"--out", killed.string()})
                  : std::vector<std::string>{"run", "--resume", killed.string(), "--progress", "1"});
    ASSERT_TRUE(ReadReportsUntil(run.reports, at)) << "the run ended before iteration " << at;
    // A checkpoint past the start lands in the background while the run goes on (until the pipe is full).
    const fs::path file = killed / "checkpoint.ckpt";
    const auto checkpointed = [&] {
      return fs::exists(file) &&
             sges::ReadCheckpoint(file.string()).at("result").at("iterations") > resumed_from;
    };
    for (int i = 0; i < 3000 && !checkpointed(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const int capacity = fcntl(run.reports, F_GETPIPE_SZ);
    ASSERT_EQ(::kill(run.pid, SIGKILL), 0);
    close(run.reports);
    EXPECT_EQ(Wait(run.pid), 128 + SIGKILL);
    const std::int64_t iteration =
        sges::ReadCheckpoint(file.string()).at("result").at("iterations").get<std::int64_t>();
    EXPECT_GT(iteration, resumed_from);            // checkpoints were written while it ran
    EXPECT_LE(iteration, at + 1 + capacity / 50);  // it went on for at most a pipe's capacity of reports
    resumed_from = iteration;
  }
  ASSERT_EQ(Sges({"run", "--resume", killed.string()}), 0);
  EXPECT_EQ(History(killed), History(full));
}

TEST(Resume, SigintCheckpointsExitsCleanlyAndResumes) {
  const fs::path full = Dir("full2"), stopped = Dir("stopped");
  ASSERT_NO_FATAL_FAILURE(RunWholeAndInterrupted(full, stopped, SIGINT));
  const std::string partial = History(stopped);
  EXPECT_LT(partial.size(), History(full).size());  // it stopped early, and wrote what it had
  EXPECT_EQ(Sges({"run", "--resume", stopped.string(), "--budget", "100"}), 2);  // below what it has spent
  ASSERT_EQ(Sges({"run", "--resume", stopped.string()}), 0);
  EXPECT_EQ(History(stopped), History(full));
}

TEST(Resume, RefusesAnotherRunsCheckpointAndACorruptOne) {
  const fs::path a = Dir("a"), b = Dir("b");
  const std::vector<std::string> small = {"run", "--dim", "30", "--k", "3", "--budget", "2000"};
  ASSERT_EQ(Sges(With(small, {"--seed", "1", "--out", a.string()})), 0);
  ASSERT_EQ(Sges(With(small, {"--seed", "2", "--out", b.string()})), 0);
  fs::copy_file(b / "checkpoint.ckpt", a / "checkpoint.ckpt", fs::copy_options::overwrite_existing);
  EXPECT_EQ(Sges({"run", "--resume", a.string()}), 2);  // seed 2's checkpoint under seed 1's config
  {
    std::fstream f(b / "checkpoint.ckpt", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x5a');
  }
  const std::string before = History(b);
  EXPECT_EQ(Sges({"run", "--resume", b.string()}), 2);
  EXPECT_EQ(History(b), before);  // nothing was overwritten
  fs::resize_file(b / "checkpoint.ckpt", 10);
  EXPECT_EQ(Sges({"run", "--resume", b.string()}), 2);
  EXPECT_EQ(Sges({"run", "--resume", Dir("none").string()}), 2);          // nothing there
  EXPECT_EQ(Sges(With(small, {"--seed", "1", "--out", a.string()})), 2);  // already holds a run
}

// A checkpoint whose result and strategy state disagree on the iteration (edited, or put together from two
// of a run's checkpoints) is refused naming it, and the run is left as it was.
TEST(Resume, RefusesACheckpointWhoseResultAndStateDisagree) {
  const fs::path a = Dir("disagree");
  ASSERT_EQ(Sges({"run", "--dim", "30", "--k", "3", "--budget", "2000", "--seed", "1", "--out", a.string()}),
            0);
  const std::string checkpoint = (a / "checkpoint.ckpt").string();
  nlohmann::json doc = sges::ReadCheckpoint(checkpoint);
  const std::int64_t iterations = doc.at("result").at("iterations").get<std::int64_t>();
  doc["result"]["iterations"] = iterations - 1;
  sges::WriteCheckpoint(checkpoint, doc);
  const std::string before = History(a);
  const sges_test::Outcome o = sges_test::Sges("run --resume " + a.string() + " --budget 4000");
  EXPECT_EQ(o.status, 2) << o.output;
  EXPECT_NE(o.output.find("sges: " + checkpoint + ": the result ends at iteration " +
                          std::to_string(iterations - 1) + ", the strategy's state at iteration " +
                          std::to_string(iterations)),
            std::string::npos)
      << o.output;
  EXPECT_EQ(History(a), before);
}

// The checkpoint holds the state and the counters, not the history: its size does not grow with the run,
// and history.csv has every completed row even when no checkpoint was asked for and the run was killed. A
// resume drops the rows a killed run wrote after its checkpoint and runs them again.
TEST(Resume, HistoryIsAppendedAndTheCheckpointHoldsNoHistory) {
  const fs::path a = Dir("append_short"), b = Dir("append_long");
  ASSERT_EQ(Sges({"run", "--dim", "30", "--k", "3", "--budget", "600", "--seed", "1", "--out", a.string()}),
            0);
  ASSERT_EQ(Sges({"run", "--dim", "30", "--k", "3", "--budget", "60000", "--seed", "1", "--out", b.string()}),
            0);
  const nlohmann::json ca = sges::ReadCheckpoint((a / "checkpoint.ckpt").string());
  const nlohmann::json cb = sges::ReadCheckpoint((b / "checkpoint.ckpt").string());
  EXPECT_FALSE(ca.at("result").contains("history"));
  EXPECT_EQ(cb.at("result").at("iterations"), 600);
  // 100 times the iterations: the same state and counters, a few bytes more for their larger integers.
  EXPECT_LT(fs::file_size(b / "checkpoint.ckpt"), fs::file_size(a / "checkpoint.ckpt") + 64);
  // A run killed with no checkpoint at all keeps the rows it completed.
  const fs::path killed = Dir("append_killed");
  const pid_t pid = Spawn({"run", "--algo", "sges", "--func", "rastrigin", "--dim", "100", "--budget",
                           "600000", "--seed", "9", "--out", killed.string()});
  for (int i = 0; i < 3000; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (fs::exists(killed / "history.csv") && fs::file_size(killed / "history.csv") > 20000) break;
  }
  kill(pid, SIGKILL);
  Wait(pid);
  EXPECT_FALSE(fs::exists(killed / "checkpoint.ckpt"));
  const std::string kept = History(killed);
  EXPECT_GT(std::count(kept.begin(), kept.end(), '\n'), 100);
  // The rows after a checkpoint are replaced by those of the resumed run: the history is the uninterrupted
  // one.
  const fs::path c = Dir("append_resumed");
  ASSERT_EQ(Sges({"run", "--dim", "30", "--k", "3", "--budget", "6000", "--seed", "1", "--checkpoint-every",
                  "20", "--out", c.string()}),
            0);
  std::ofstream(c / "history.csv", std::ios::app) << "61,6100,1,,,,,\n";  // a row past the checkpoint
  ASSERT_EQ(Sges({"run", "--resume", c.string(), "--budget", "60000"}), 0);
  EXPECT_EQ(History(c), History(b));
}

// The budget only says where a run stops: a run resumed with a larger one goes on exactly as a run given that
// budget from the start, for every strategy (each had asked for the batch that no longer fitted when it
// stopped), and the new budget is recorded for the next --resume.
TEST(Resume, ResumedWithALargerBudgetRunsOnAsIfGivenItFromTheStart) {
  for (const std::string algo : {"es", "sges", "ges", "asebo", "cmaes"}) {
    SCOPED_TRACE(algo);
    const std::vector<std::string> small = {"run", "--algo", algo, "--dim", "30", "--k", "3", "--seed", "4"};
    const fs::path whole = Dir("whole_" + algo), extended = Dir("extended_" + algo);
    ASSERT_EQ(Sges(With(small, {"--budget", "6000", "--out", whole.string()})), 0);
    ASSERT_EQ(Sges(With(small, {"--budget", "2500", "--out", extended.string()})), 0);
    const std::string first = History(extended);
    EXPECT_LT(first.size(), History(whole).size());
    ASSERT_EQ(Sges({"run", "--resume", extended.string(), "--budget", "6000"}), 0);
    EXPECT_EQ(History(extended), History(whole));
    const std::string text = sges_test::ReadFile(extended / "config.json");
    EXPECT_NE(text.find("\"budget\": 6000"), std::string::npos) << text;
    // Complete under the recorded budget: a plain resume changes nothing; so does a smaller budget.
    ASSERT_EQ(Sges({"run", "--resume", extended.string()}), 0);
    ASSERT_EQ(Sges({"run", "--resume", extended.string(), "--budget", "3000"}), 0);
    EXPECT_EQ(History(extended), History(whole));
  }
}

TEST(Resume, ResumedWithAHigherIterationLimitRunsOn) {
  const std::vector<std::string> small = {"run", "--algo", "sges", "--dim", "30", "--k", "3", "--seed", "5"};
  const fs::path whole = Dir("whole_iters"), extended = Dir("extended_iters");
  ASSERT_EQ(Sges(With(small, {"--max-iterations", "40", "--out", whole.string()})), 0);
  ASSERT_EQ(Sges(With(small, {"--max-iterations", "15", "--out", extended.string()})), 0);
  EXPECT_LT(History(extended).size(), History(whole).size());
  ASSERT_EQ(Sges({"run", "--resume", extended.string(), "--max-iterations", "40"}), 0);
  EXPECT_EQ(History(extended), History(whole));
  // The limit lifted but an evaluation budget under what was spent: nothing to do, and nothing rewritten.
  const std::string before = sges_test::ReadFile(extended / "config.json");
  ASSERT_EQ(Sges({"run", "--resume", extended.string(), "--max-iterations", "0", "--budget", "200"}), 0);
  EXPECT_EQ(sges_test::ReadFile(extended / "config.json"), before);
  EXPECT_EQ(History(extended), History(whole));
}

// The options beyond the paper's (fitness shaping, weight decay, box bounds, restarts) are recorded and
// restored: a run stopped early and resumed equals the run given the whole limit from the start.
TEST(Resume, ShapingWeightDecayBoundsAndRestartsResumeAsIfRunWhole) {
  const std::vector<std::vector<std::string>> runs = {
      {"--algo", "es", "--fitness-shaping", "centered-ranks", "--weight-decay", "0.1"},
      {"--algo", "sges", "--k", "3", "--step", "adam", "--weight-decay", "0.01", "--lower", "-0.5", "--upper",
       "0.5"},
      {"--algo", "cmaes", "--lower", "-1", "--upper", "0.25", "--restarts", "bipop"},
      {"--algo", "sep-cmaes", "--lower", "-2"}};
  int i = 0;
  for (const auto& options : runs) {
    SCOPED_TRACE(options[1]);
    const std::vector<std::string> small =
        With({"run", "--func", "rastrigin", "--dim", "30", "--seed", "6"}, options);
    const fs::path whole = Dir("whole_beyond_" + std::to_string(i)),
                   part = Dir("part_beyond_" + std::to_string(i));
    ++i;
    ASSERT_EQ(Sges(With(small, {"--max-iterations", "40", "--out", whole.string()})), 0);
    ASSERT_EQ(Sges(With(small, {"--max-iterations", "15", "--out", part.string()})), 0);
    EXPECT_LT(History(part).size(), History(whole).size());
    ASSERT_EQ(Sges({"run", "--resume", part.string(), "--max-iterations", "40"}), 0);
    EXPECT_EQ(History(part), History(whole));
  }
}

// A run killed while it wrote one of its files leaves "<file>.tmp.<pid>" behind. The next process that
// writes the run removes those of the run's own files whose process is gone, and nothing else: not those of
// a live process, of other files, or of another run in a directory the run shares.
TEST(Resume, RemovesTheTemporariesOfKilledProcessesAndNothingElse) {
  const std::vector<std::string> small = {"run", "--dim", "30", "--k", "3", "--seed", "3"};
  const std::string dead = std::to_string(sges_test::DeadPid()), live = std::to_string(::getpid());
  const auto touch = [](const fs::path& dir, const std::vector<std::string>& names) {
    for (const auto& name : names) std::ofstream(dir / name) << "x";
  };
  const fs::path dir = Dir("temporaries");
  ASSERT_EQ(Sges(With(small, {"--budget", "1000", "--out", dir.string()})), 0);
  const std::vector<std::string> stale = {"history.csv.tmp." + dead, "checkpoint.ckpt.tmp." + dead,
                                          "config.json.tmp." + dead};
  const std::vector<std::string> kept = {"history.csv.tmp." + live, "checkpoint.ckpt.tmp." + live,
                                         "notes.txt.tmp." + dead, "history.csv.tmp.0" + dead,
                                         "history.csv.bak." + dead};
  touch(dir, stale);
  touch(dir, kept);
  ASSERT_EQ(Sges({"run", "--resume", dir.string(), "--budget", "2000"}), 0);
  for (const auto& name : stale) EXPECT_FALSE(fs::exists(dir / name)) << name;
  for (const auto& name : kept) EXPECT_TRUE(fs::exists(dir / name)) << name;

  // --out FILE.csv: the run's three files, in a directory it shares with the run b.csv.
  const fs::path shared = Dir("shared");
  fs::create_directories(shared);
  const std::vector<std::string> own = {"a.csv.tmp." + dead, "a.ckpt.tmp." + dead,
                                        "a.config.json.tmp." + dead};
  const std::vector<std::string> others = {"b.csv.tmp." + dead, "b.ckpt.tmp." + dead, "a.json.tmp." + dead};
  touch(shared, own);
  touch(shared, others);
  ASSERT_EQ(Sges(With(small, {"--budget", "1000", "--out", (shared / "a.csv").string()})), 0);
  for (const auto& name : own) EXPECT_FALSE(fs::exists(shared / name)) << name;
  for (const auto& name : others) EXPECT_TRUE(fs::exists(shared / name)) << name;
}

}  // namespace
