// End-to-end tests of the sges command line: exit statuses and output files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_support.h"
#include "scratch_dir.h"

namespace {

using sges_test::Outcome;
using sges_test::Sges;

std::filesystem::path TempDir() { return sges_test::ScratchDir("sges_cli_test"); }

// The lines of a command's output.
std::vector<std::string> Lines(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Returns whether some line of output is exactly line.
bool HasLine(const std::string& output, const std::string& line) {
  for (const std::string& l : Lines(output)) {
    if (l == line) return true;
  }
  return false;
}

// Returns success if o is a usage error (exit status 2) and one line of its output is exactly line.
::testing::AssertionResult ExitsTwoWithLine(const Outcome& o, const std::string& line) {
  if (o.status == 2 && HasLine(o.output, line)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "exit status " << o.status << ", expected 2 with the line '" << line << "'; the output:\n"
         << o.output;
}

// The flag is named in the error line itself (as a word of it), not merely somewhere in the output.
TEST(Cli, UnknownFlagExitsTwoNamingIt) {
  const Outcome o = Sges("run --bogus 3");
  EXPECT_EQ(o.status, 2);
  const std::string error = "sges: The following arguments were not expected: ";
  bool named = false;
  for (const std::string& line : Lines(o.output)) {
    if (line.rfind(error, 0) != 0) continue;
    std::istringstream words(line.substr(error.size()));
    for (std::string word; words >> word;) named = named || word == "--bogus";
  }
  EXPECT_TRUE(named) << o.output;
}

// Each refusal is one line that names the flag, the library field behind it and the value.
TEST(Cli, BadValuesExitTwoNamingFieldAndValue) {
  struct Case {
    const char* args;
    const char* says;
    bool whole_line;  // the message is a line of its own
  };
  for (const Case& c : std::vector<Case>{
           {"run --sigma -1 --seed 1 --dim 10 --k 3 --budget 100",
            "sges: --sigma: sigma = -1 must be a finite number > 0", true},
           {"run --algo nope --seed 1", "sges: --algo: nope not in {es,sges,ges,asebo,cmaes,sep-cmaes}",
            true},
           {"run --k 0 --seed 1 --dim 10 --budget 100", "sges: --k: subspace_dim = 0 must be >= 1", true},
           {"run --dim abc", "sges: Could not convert: --dim = abc", true},
           {"run --dim 0", "--dim: 0 must be >= 1", false},
           {"run --budget 1.5", "--budget: 1.5 must be a whole number from 1 to 9e18", false},
           {"run --budget 1e30", "--budget: 1e+30 must be a whole number from 1 to 9e18", false},
           {"run --func ackley --seed 1", "sges: --func: ackley not in {sphere,rosenbrock,rastrigin,lunacek}",
            true},
           // CLI11 alone reads -1 into the unsigned seed as 2^64 - 1.
           {"run --seed -1 --dim 10 --k 3 --budget 100",
            "--seed: '-1' must be a whole number from 0 to 18446744073709551615", false},
           // A pool of 1e5 threads took minutes to start before the bound.
           {"run --threads 100000 --seed 1 --dim 10 --k 3 --budget 100",
            "--threads: 100000 must be between 1 and 4096", false}}) {
    SCOPED_TRACE(c.args);
    const Outcome o = Sges(c.args);
    EXPECT_TRUE(c.whole_line ? ExitsTwoWithLine(o, c.says) : sges_test::ExitsTwoSaying(o, c.says));
  }
  // Without --seed the drawn seed is announced only for a run that goes ahead, not before a usage error.
  const Outcome o = Sges("run --algo nope");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.output.find("seed:"), std::string::npos) << o.output;
}

// CLI11 alone clamps a seed above 2^64 - 1 to it, takes "" for no seed (one is drawn) and "010" for octal 8.
TEST(Cli, SeedsOutOfRangeOrEmptyExitTwoNamingSeedAndValue) {
  const std::string small = " --dim 10 --k 3 --budget 200";
  const std::string bound = " must be a whole number from 0 to 18446744073709551615";
  for (const std::string& command : {"run" + small, std::string("train --env Swimmer-v2 --quiet"),
                                     std::string("eval --policy no-such-policy.json")}) {
    SCOPED_TRACE(command);
    Outcome o = Sges(command + " --seed 18446744073709551616");
    EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--seed: '18446744073709551616'" + bound));
    o = Sges(command + " --seed 99999999999999999999999");
    EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--seed: '99999999999999999999999'" + bound));
    o = Sges(command + " --seed ''");
    EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--seed: ''" + bound));
    EXPECT_EQ(o.output.find("(drawn"), std::string::npos) << o.output;  // none drawn
  }
  Outcome o = Sges("run --seed 18446744073709551615" + small);
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("seed=18446744073709551615 "), std::string::npos) << o.output;
  o = Sges("run --seed 010" + small);
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("seed=10 "), std::string::npos) << o.output;
  // The same in a config file: a number past 2^64 - 1 is read as a double.
  const auto dir = TempDir();
  std::ofstream(dir / "big.json") << R"({"command": "run", "options": {"seed": 18446744073709551616}})";
  o = Sges("run --config " + (dir / "big.json").string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--seed: '1.8446744073709552e+19'" + bound));
  std::ofstream(dir / "empty.json") << R"({"command": "run", "options": {"seed": ""}})";
  o = Sges("run --config " + (dir / "empty.json").string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--seed: ''" + bound));
  std::filesystem::remove_all(dir);
}

// Each refused run option leaves --out as it was (a config.json written before Minimize refused the option
// made the corrected command fail with "already holds a run"), and no drawn seed is announced before it.
TEST(Cli, RefusedRunOptionsWriteNothing) {
  const auto dir = TempDir();
  const std::string out = (dir / "vo").string();
  struct Case {
    std::string flags;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {"--variance-every -1", "--variance-every: -1 must be >= 1"},
           {"--variance-repeats 1", "--variance-repeats: 1 must be 0 (off) or >= 2"},
           {"--max-iterations -1", "--max-iterations: -1 must be >= 0 (0: none)"},
           {"--progress -5", "--progress: -5 must be >= 0 (0: none)"},
           {"--target nan", "--target: nan must be a number below inf"},
           {"--target inf", "--target: inf must be a number below inf"},
           // options the algorithm does not use are checked all the same
           {"--algo es --alpha-max inf", "--alpha-max: AlphaRuleOptions: alpha_max = inf must be in (0, 1)"},
           {"--algo sges --ges-alpha nan",  // the flag's earlier name
            "--ges-isotropic-weight: GuidedOptions: isotropic_weight = nan must be in [0, 1]"},
           {"--algo cmaes --lr inf", "--lr: StepOptions: learning_rate = inf must be a finite number > 0"},
           {"--algo cmaes --lambda -7",
            "--lambda: CmaesOptions: population = -7 must be >= 2 (or 0 for 2 * --pop)"},
           {"--algo cmaes --cmaes-pop 1",
            "--lambda: CmaesOptions: population = 1 must be >= 2 (or 0 for 2 * --pop)"},
           {"--algo cmaes --pop 0", "--pop: GradientEsOptions: num_directions = 0 must be >= 1"},
           // sigma0 = 0 is the library's "default"; on the command line it ran silently
           {"--algo cmaes --sigma 0", "--sigma: sigma = 0 must be a finite number > 0"},
           {"--algo sep-cmaes --sigma -1", "--sigma: sigma = -1 must be a finite number > 0"},
           {"--algo sep-cmaes --pop 1073741824",
            "--pop: CmaesOptions: population = 1073741824 must be <= 1073741823 (lambda is 2 * pop)"}}) {
    SCOPED_TRACE(c.flags);
    const Outcome o = Sges("run --dim 10 --k 3 --budget 200 " + c.flags + " --out " + out);
    EXPECT_TRUE(sges_test::ExitsTwoSaying(o, c.expected));
    EXPECT_EQ(o.output.find("(drawn"), std::string::npos) << o.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << o.output;
  }
  const Outcome o =
      Sges("run --dim 10 --k 3 --budget 200 --variance-every 2 --variance-repeats 2 --out " + out);
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "config.json"));
  std::filesystem::remove_all(dir);
}

// --force with --resume was ignored without a word.
TEST(Cli, ResumeExcludesOutAndForce) {
  const auto dir = TempDir();
  std::ofstream(dir / "config.json") << R"({"command": "run", "options": {}})";
  Outcome o = Sges("run --resume " + dir.string() + " --force");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--force excludes --resume"));
  o = Sges("run --resume " + dir.string() + " --out other-run");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--out excludes --resume"));
  std::filesystem::remove_all(dir);
}

// An --out that is a file is refused before anything runs, --force or not (sges compare refuses it alike).
TEST(Cli, AnOutputThatIsAFileExitsTwo) {
  const auto file = TempDir() / "a-file";
  std::ofstream(file) << "x";
  for (const std::string force : {"", " --force"}) {
    const Outcome o =
        Sges("run --algo es --func sphere --dim 10 --budget 400 --seed 1 --out " + file.string() + force);
    EXPECT_TRUE(
        sges_test::ExitsTwoSaying(o, "sges: --out: '" + file.string() + "' exists and is not a directory"));
  }
  const Outcome o = Sges(
      "compare --funcs sphere --algos es --seeds 1 --lrs 0.5 --dim 10 --budget 400 --ks none "
      "--variance-repeats 0 --noise-table 65536 --out " +
      file.string());
  EXPECT_TRUE(
      sges_test::ExitsTwoSaying(o, "sges: --out: '" + file.string() + "' exists and is not a directory"));
  EXPECT_EQ(sges_test::ReadFile(file), "x");
  std::filesystem::remove(file);
}

TEST(Cli, RunWritesTheCsvAndConfigAndRefusesToOverwrite) {
  const auto dir = TempDir();
  const std::string csv = (dir / "run.csv").string();
  std::filesystem::remove(csv);
  Outcome o = Sges("run --algo sges --func sphere --dim 30 --k 3 --budget 2000 --seed 5 --out " + csv);
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("final_loss="), std::string::npos);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "iteration,evaluations,loss,alpha,subspace_fraction,cosine,variance,seconds");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 21);  // the start and 20 iterations of 100 evaluations
  EXPECT_TRUE(std::filesystem::exists(dir / "run.config.json"));
  o = Sges("run --dim 30 --k 3 --budget 2000 --seed 5 --out " + csv);
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "already holds a run"));
  // The config re-runs the same result; a flag on the command line overrides it.
  const std::string again = (dir / "again.csv").string();
  std::filesystem::remove(again);
  o = Sges("run --config " + (dir / "run.config.json").string() + " --out " + again);
  ASSERT_EQ(o.status, 0) << o.output;
  std::ifstream a(csv), b(again);
  std::string la, lb;
  int compared = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    EXPECT_EQ(la.substr(0, la.rfind(',')), lb.substr(0, lb.rfind(',')));  // all but seconds
    ++compared;
  }
  EXPECT_EQ(compared, 22);
  std::filesystem::remove_all(dir);
}

// Each message names the file (and says JSON: CLI11's own message for an unknown key spoke of INI).
TEST(Cli, MalformedConfigExitsTwoNamingTheFile) {
  const auto dir = TempDir();
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"({"command": "run", "options": {"seed": 1, "no-such-flag": 3}})";
  Outcome o = Sges("run --config " + bad);
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "--config: '" + bad + "' has an unknown option 'no-such-flag' for sges run"));
  EXPECT_EQ(o.output.find("INI"), std::string::npos) << o.output;
  const std::string broken = (dir / "broken.json").string();
  std::ofstream(broken) << "{\"seed\": ";
  o = Sges("run --config " + broken);
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--config: '" + broken + "' is not valid JSON ("));
  std::ofstream(broken) << "{";
  o = Sges("--config " + broken + " run");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--config: '" + broken + "' is not valid JSON ("));
  const std::string other = (dir / "other.json").string();
  std::ofstream(other) << R"({"command": "train", "options": {}})";
  o = Sges("run --config " + other);
  EXPECT_TRUE(
      sges_test::ExitsTwoSaying(o, "--config: '" + other + "' is for 'sges train', not this command"));
  const std::string nested = (dir / "nested.json").string();
  std::ofstream(nested) << R"({"command": "run", "options": {"dim": {"n": 3}}})";
  o = Sges("run --config " + nested);
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "--config: '" + nested + "' has an object for option 'dim'"));
  std::filesystem::remove_all(dir);
}

// Options of sges run in a config file, and what the refusal says of them after naming the file.
struct ConfigCase {
  std::string options;   ///< JSON members of "options", such as "dim": -3.
  std::string expected;  ///< What the message says after "sges: --config: '<file>': ".
};

// Writes each case's options after the members common (such as "budget": 100, ) to dir/<stem><i>.json and
// expects `sges run --config` of the file to exit 2 naming the file, then saying what the case expects.
void ExpectConfigRefusals(const std::filesystem::path& dir, const std::string& stem,
                          const std::string& common, const std::vector<ConfigCase>& cases) {
  int i = 0;
  for (const ConfigCase& c : cases) {
    SCOPED_TRACE(c.options);
    const std::string file = (dir / (stem + std::to_string(i++) + ".json")).string();
    std::ofstream(file) << R"({"command": "run", "options": {)" << common << c.options << "}}";
    EXPECT_TRUE(sges_test::ExitsTwoSaying(Sges("run --config " + file),
                                          "sges: --config: '" + file + "': " + c.expected));
  }
}

// A value a config file gives is refused as on the command line, and the message names the file too; a flag
// given on the command line overrides the file's value, and its message names no file.
TEST(Cli, BadValueInAConfigExitsTwoNamingTheFile) {
  const auto dir = TempDir();
  ExpectConfigRefusals(
      dir, "bad", R"("budget": 100, )",
      {{R"("dim": "abc")", "Could not convert: --dim = abc"},
       {R"("dim": -3)", "--dim: -3 must be >= 1"},
       {R"("seed": "x")", "--seed: 'x' must be a whole number"},
       {R"("algo": "cmaes", "cmaes-pop": 1, "dim": 5)",
        "--lambda: CmaesOptions: population = 1 must be >= 2"},
       {R"("dim": 10, "k": 3, "variance-repeats": 1)", "--variance-repeats: 1 must be 0 (off) or >= 2"}});
  const std::string file = (dir / "dim.json").string();
  std::ofstream(file) << R"({"command": "run", "options": {"dim": -3}})";
  Outcome o = Sges("run --config " + file + " --dim -4");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "sges: --dim: -4 must be >= 1"));
  EXPECT_EQ(o.output.find(file), std::string::npos) << o.output;
  // A bad command-line value is named alone, whatever else the file holds.
  o = Sges("run --config " + file + " --budget 0");
  EXPECT_TRUE(sges_test::ExitsTwoSaying(o, "sges: --budget: 0 must be a whole number"));
  EXPECT_EQ(o.output.find(file), std::string::npos) << o.output;
  // The config.json that --resume reads is named after --resume; sges compare's compare.json too.
  const auto run = dir / "edited";
  std::filesystem::create_directories(run);
  std::ofstream(run / "config.json") << R"({"command": "run", "options": {"dim": -3}})";
  o = Sges("run --resume " + run.string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "sges: --resume: '" + (run / "config.json").string() + "': --dim: -3 must be >= 1"));
  std::ofstream(dir / "compare.json") << R"({"command": "compare", "options": {"pop": 0}})";
  o = Sges("compare --config " + (dir / "compare.json").string() + " --out " + (dir / "cmp").string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "sges: --config: '" + (dir / "compare.json").string() + "': --pop: 0 must be >= 1"));
  std::filesystem::remove_all(dir);
}

// A config value that only the library refuses (a field the command line passes on without a check of its
// own, so that the library's message names the field, not a flag) names the file and the flag too: the field
// is traced to the flag that set it. Such messages named neither; those of values given on the command line
// name the flag and no file.
TEST(Cli, LibraryRefusalOfAConfigValueNamesTheFile) {
  const auto dir = TempDir();
  ExpectConfigRefusals(
      dir, "lib", R"("seed": 1, "budget": 100, )",
      {{R"("sigma": "nan")", "--sigma: sigma = nan must be a finite number > 0"},
       {R"("pop": 0)", "--pop: GradientEsOptions: num_directions = 0 must be >= 1"},
       {R"("elite": 60)", "--elite: GradientEsOptions: num_elite = 60 must be in [0, num_directions = 50]"},
       {R"("noise-table": -5)", "--noise-table: GradientEsOptions: noise_table_size = -5 must be >= 1"},
       {R"("noise-table": 5)",
        "--noise-table: GradientEsOptions: noise_table_size = 5 must be >= the dimension n = 1000"},
       {R"("normalization": "bogus")", "--normalization: bogus not in {gaussian,exact-norm}"},
       {R"("lr": -0.5)", "--lr: StepOptions: learning_rate = -0.5 must be a finite number > 0"},
       {R"("step": "momentum", "momentum": 1.5)",
        "--momentum: StepOptions: momentum = 1.5 must be in [0, 1)"},
       {R"("step": "bogus")", "--step: bogus not in {sgd,momentum,adam}"},
       {R"("k": 0)", "--k: subspace_dim = 0 must be >= 1"},
       {R"("dim": 10)", "--k: SelfGuidedOptions: subspace_dim = 20 must be < the dimension n = 10"},
       {R"("alpha-min": 0.9, "alpha-max": 0.8)",
        "--alpha-min: SelfGuidedOptions: alpha.alpha_min = 0.9 must be <= alpha_max = 0.8"},
       {R"("delta": 0.5)", "--delta: AlphaRuleOptions: delta = 0.5 must be a finite number > 1"},
       {R"("exploration": "bogus")", "--exploration: bogus not in {full,complement}"},
       {R"("algo": "bogus")", "--algo: bogus not in {es,sges,ges,asebo,cmaes,sep-cmaes}"},
       {R"("func": "ackley")", "--func: ackley not in {sphere,rosenbrock,rastrigin,lunacek}"},
       {R"("algo": "ges", "ges-alpha": 2)",
        "--ges-isotropic-weight: GuidedOptions: isotropic_weight = 2 must be in [0, 1]"},
       {R"("algo": "asebo", "asebo-threshold": 1.5)",
        "--asebo-threshold: AseboSamplerOptions: threshold = 1.5 must be in (0, 1]"},
       {R"("algo": "asebo", "asebo-min-components": 0)",
        "--asebo-min-components: AseboSamplerOptions: min_components = 0 must be >= 1"},
       {R"("algo": "asebo", "asebo-alpha0": 0)",
        "--asebo-isotropic-weight0: AseboSamplerOptions: isotropic_weight0 = 0 must be in (0, 1]"},
       {R"("algo": "asebo", "asebo-truncation": 1)",
        "--asebo-truncation: AseboSamplerOptions: truncation = 1 must be in [0, 1)"},
       {R"("algo": "asebo", "asebo-ratio": "bogus")",
        "--asebo-ratio: bogus not in {in-over-out,out-over-in}"},
       {R"("algo": "asebo", "asebo-complement": "bogus")", "--asebo-complement: bogus not in {full,history}"},
       {R"("algo": "asebo", "warmup": 0)", "--warmup: warmup = 0 must be >= 1"},
       {R"("algo": "cmaes", "sigma": -1)", "--sigma: sigma = -1 must be a finite number > 0"},
       {R"("algo": "cmaes", "eigen-gap": -1)",
        "--eigen-gap: CmaesOptions: eigen_gap = -1 must be a finite number >= 0"},
       {R"("algo": "sep-cmaes", "cmaes-threads": 0)",
        "--cmaes-threads: CmaesOptions: threads = 0 must be in [1, 4096]"},
       {R"("algo": "cmaes", "cmaes-max-cond": -1)",
        "--cmaes-max-cond: CmaesOptions: max_condition = -1 must be a finite number >= 1 (or 0 for no "
        "stop)"},
       {R"("cmaes-max-cond": 0.5)",  // checked for every algorithm
        "--cmaes-max-cond: CmaesOptions: max_condition = 0.5 must be a finite number >= 1 (or 0 for no "
        "stop)"}});
  // The command line's value overrides the file's, and its message names no file; so does one of a field
  // set by the command line that the message names before the file's (warmup, then k).
  const std::string file = (dir / "sigma.json").string();
  std::ofstream(file) << R"({"command": "run", "options": {"seed": 1, "budget": 100, "sigma": -1, "k": 5}})";
  for (const auto& [flags, expected] : std::vector<std::pair<std::string, std::string>>{
           {"--sigma -2", "sges: --sigma: sigma = -2 must be a finite number > 0"},
           {"--sigma 0.1 --warmup 3",
            "sges: --warmup: SelfGuidedOptions: warmup = 3 must be >= subspace_dim = 5"},
           {"--sigma 0.1 --dim 4",
            "sges: --config: '" + file +
                "': --k: SelfGuidedOptions: subspace_dim = 5 must be < the dimension n = 4"}}) {
    SCOPED_TRACE(flags);
    const Outcome o = Sges("run --config " + file + " " + flags);
    EXPECT_TRUE(sges_test::ExitsTwoSaying(o, expected));
    if (expected.find(file) == std::string::npos) {
      EXPECT_EQ(o.output.find(file), std::string::npos) << o.output;
    }
  }
  // The config.json that --resume reads, after a run whose config was then edited.
  const auto run = dir / "resumed";
  Outcome o = Sges("run --seed 1 --dim 10 --k 3 --budget 100 --out " + run.string());
  ASSERT_EQ(o.status, 0) << o.output;
  nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(run / "config.json"));
  config["options"]["lr"] = -0.5;
  std::ofstream(run / "config.json") << config.dump(2);
  o = Sges("run --resume " + run.string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "sges: --resume: '" + (run / "config.json").string() +
             "': --lr: StepOptions: learning_rate = -0.5 must be a finite number > 0"));
  // sges compare: its preflight names --algos and --k, which no one gave here.
  std::ofstream(dir / "compare.json")
      << R"({"command": "compare", "options": {"dim": 50, "noise-table": 5}})";
  o = Sges("compare --config " + (dir / "compare.json").string() + " --out " + (dir / "cmp").string());
  EXPECT_TRUE(sges_test::ExitsTwoSaying(
      o, "sges: --config: '" + (dir / "compare.json").string() +
             "': --algos es with --k 20: --noise-table: GradientEsOptions: noise_table_size = 5 "
             "must be >= the dimension n = 50"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, NonFiniteRunExitsOne) {
  // Sphere with a learning rate of 1e200 overflows to inf in the first step: the loss of the iterate after
  // iteration 1 is inf, and the run stops there, naming it.
  const Outcome o = Sges("run --algo es --func sphere --dim 20 --lr 1e200 --budget 100000 --seed 1");
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_TRUE(HasLine(o.output, "sges: run failed: objective returned inf at the iterate after iteration 1"))
      << o.output;
  EXPECT_NE(o.output.find(" iterations=1 evaluations=100 final_loss=inf "), std::string::npos) << o.output;
  EXPECT_NE(o.output.find(" termination=non_finite_value\n"), std::string::npos) << o.output;
}

// A budget below one iteration's batch (here 2 x 50 evaluations) runs nothing: said, not an error. It ran
// without a word.
TEST(Cli, BudgetBelowOneIterationSaysNothingRan) {
  Outcome o = Sges("run --algo es --dim 10 --budget 99 --seed 1");
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("iterations=0 "), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("sges: note: --budget 99 is less than one iteration's evaluations: nothing ran"),
            std::string::npos)
      << o.output;
  o = Sges("run --algo es --dim 10 --budget 100 --seed 1");
  EXPECT_EQ(o.status, 0) << o.output;
  EXPECT_NE(o.output.find("iterations=1 "), std::string::npos) << o.output;
  EXPECT_EQ(o.output.find("nothing ran"), std::string::npos) << o.output;
}

// Each name is the first word of its own line in its section ("algorithms (--algo):" or "functions
// (--func), ..."): a name inside another's line or description (es in sges) does not count.
TEST(Cli, ListShowsAlgorithmsAndFunctions) {
  const Outcome o = Sges("list");
  EXPECT_EQ(o.status, 0);
  std::map<std::string, std::set<std::string>> entries;  // section heading -> first words of its lines
  std::string section;
  for (const std::string& line : Lines(o.output)) {
    if (line.empty()) continue;
    if (line[0] != ' ') {
      section = line.substr(0, line.find(' '));
      continue;
    }
    std::istringstream words(line);
    std::string first;
    words >> first;
    entries[section].insert(first);
  }
  for (const char* name : {"es", "sges", "ges", "asebo", "cmaes", "sep-cmaes"}) {
    EXPECT_EQ(entries["algorithms"].count(name), 1u) << name << "\n" << o.output;
  }
  for (const char* name : {"sphere", "rosenbrock", "rastrigin", "lunacek"}) {
    EXPECT_EQ(entries["functions"].count(name), 1u) << name << "\n" << o.output;
  }
}

}  // namespace
