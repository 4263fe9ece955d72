// Walks every options description: each field round-trips through text, JSON and the struct, is refused
// with its own key, and on the command line is a flag that reaches config.json and names itself when refused.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_support.h"
#include "scratch_dir.h"
#include "sges/cmaes/cmaes_options.h"
#include "sges/es/factories.h"
#include "sges/rl/trainer.h"

namespace sges {
namespace {

// Returns an accepted value of f other than its default.
OptionValue OtherValue(const OptionField& f) {
  switch (f.kind) {
    case OptionKind::kBool:
      return !std::get<bool>(f.default_value);
    case OptionKind::kChoice:
      for (const auto& c : f.choices) {
        if (c != std::get<std::string>(f.default_value)) return c;
      }
      break;
    case OptionKind::kUnsigned:
      return std::get<std::uint64_t>(f.default_value) + 1;
    case OptionKind::kInt: {
      const std::int64_t d = std::get<std::int64_t>(f.default_value);
      for (std::int64_t v : {d + 1, d + 2, d - 1}) {
        if (f.range.Accepts(static_cast<double>(v))) return v;
      }
      break;
    }
    case OptionKind::kDouble: {
      const double d = std::get<double>(f.default_value);
      const double mid =
          std::isfinite(f.range.min) && std::isfinite(f.range.max) ? (f.range.min + f.range.max) / 2 : d + 1;
      for (double v : {d * 1.5, d + 0.5, mid}) {
        if (v != d && f.range.Accepts(v)) return v;
      }
      break;
    }
    case OptionKind::kNumbers:
      return std::vector<double>{1.5};
  }
  ADD_FAILURE() << f.key << ": no other accepted value";
  return f.default_value;
}

// Returns text that f refuses: a number outside its range, a name that is no choice, a word for a number.
std::string RefusedText(const OptionField& f) {
  if (f.kind == OptionKind::kChoice) return "bogus";
  if (f.kind == OptionKind::kBool || f.kind == OptionKind::kUnsigned) return "maybe";
  if (std::isfinite(f.range.min)) {  // as the library writes it back; below the special value too
    const double below =
        f.range.has_special && f.range.special == f.range.min - 1 ? f.range.min - 2 : f.range.min - 1;
    return ToText(below);
  }
  if (std::isfinite(f.range.max)) return ToText(f.range.max + 1);
  return "abc";
}

template <class T>
void WalkDescription(const OptionsDescription<T>& d) {
  for (const OptionField& f : d.fields()) {
    SCOPED_TRACE(d.type() + " " + f.key);
    const OptionValue v = f.Checked(OtherValue(f));
    T o;
    d.Set(&o, f.key, v);
    EXPECT_EQ(d.Get(o, f.key), v);
    EXPECT_EQ(f.Parse(ToText(v)), v);  // text round trip, as the command line reads it
    T back;
    d.FromJson(d.ToJson(o), &back);  // JSON round trip, as config files and checkpoints read it
    EXPECT_EQ(d.Get(back, f.key), v);
    EXPECT_EQ(d.ToJson(back), d.ToJson(o));
    const std::string bad = RefusedText(f);
    try {
      d.SetText(&o, f.key, bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const OptionError& e) {
      EXPECT_EQ(e.key(), f.key);
      EXPECT_EQ(e.type(), f.owner);
      EXPECT_EQ(e.field(), f.member);
      EXPECT_EQ(e.value(), bad);
    }
    EXPECT_EQ(d.Get(o, f.key), v);  // a refused value leaves the field as it was
  }
}

TEST(OptionFlags, EveryFieldRoundTripsThroughTextAndJsonAndIsRefusedByItsKey) {
  WalkDescription(VanillaEsOptions::Description());
  WalkDescription(SgesOptions::Description());
  WalkDescription(GuidedEsOptions::Description());
  WalkDescription(AseboOptions::Description());
  WalkDescription(CmaesOptions::Description());
  WalkDescription(rl::TrainerOptions::Description());
}

// The command line's algorithms with their options' fields, in the registry's order.
struct Algorithm {
  std::string name;
  std::vector<OptionField> fields;
};

std::vector<Algorithm> Algorithms() {
  return {{"es", VanillaEsOptions::Description().fields()},
          {"sges", SgesOptions::Description().fields()},
          {"ges", GuidedEsOptions::Description().fields()},
          {"asebo", AseboOptions::Description().fields()},
          {"cmaes", CmaesOptions::Description().fields()}};
}

std::string Flag(const OptionField& f, const OptionValue& v) {
  if (f.kind == OptionKind::kBool) return std::get<bool>(v) ? "--" + f.key : "--no-" + f.key;
  return "--" + f.key + " " + ToText(v);
}

// For every key of every algorithm's options (the seed is the command's own): the flag's value reaches
// config.json, the flag refuses a bad value naming itself, and so does a config file's value.
TEST(OptionFlags, EveryStrategyFieldIsAFlagThatReachesConfigJsonAndNamesItselfWhenRefused) {
  const auto dir = sges_test::ScratchDir("sges_option_flags");
  const std::string help = sges_test::Sges("run --help").output;
  std::set<std::string> seen;
  for (const Algorithm& a : Algorithms()) {
    for (const OptionField& f : a.fields) {
      if (f.key == "seed" || !seen.insert(f.key).second) continue;
      SCOPED_TRACE(a.name + " --" + f.key);
      EXPECT_TRUE(help.find("--" + f.key + " ") != std::string::npos ||
                  help.find("--" + f.key + ",") != std::string::npos);
      std::string base = "run --algo " + a.name + " --func sphere --dim 30 --budget 40 --seed 1";
      if (f.key != "k") base += " --k 3";
      if (f.key != "pop") base += " --pop 4";
      // The restart options other than restarts are refused without restarts (they would do nothing).
      if (f.name.rfind("restart.", 0) == 0 && f.key != "restarts") base += " --restarts ipop";
      // The next value after noise-table's default (0, sized to n) is 1 entry, which the run refuses for
      // n = 30 (IsValid's cross-field check): one block of entries is a value the run takes.
      const OptionValue v =
          f.key == "noise-table" ? OptionValue(NoiseTable::kBlockSize) : f.Checked(OtherValue(f));
      const auto out = dir / f.key;
      sges_test::Outcome o = sges_test::Sges(base + " " + Flag(f, v) + " --out " + out.string());
      ASSERT_EQ(o.status, 0) << o.output;
      const nlohmann::json config = nlohmann::json::parse(sges_test::ReadFile(out / "config.json"));
      EXPECT_EQ(config.at("options").at(f.key), ToJsonValue(v));
      const std::string bad = RefusedText(f);
      o = sges_test::Sges(base + " --" + f.key + "=" + bad);
      EXPECT_EQ(o.status, 2) << o.output;
      EXPECT_EQ(o.output.rfind("sges: --" + f.key + ": ", 0), 0u) << o.output;
      const auto file = dir / (f.key + ".json");
      nlohmann::json bad_config = {{"command", "run"},
                                   {"options", {{"algo", a.name}, {"dim", 30}, {"seed", 1}}}};
      if (base.find("--restarts") != std::string::npos) bad_config["options"]["restarts"] = "ipop";
      bad_config["options"][f.key] = bad;
      std::ofstream(file) << bad_config.dump();
      o = sges_test::Sges("run --config " + file.string());
      EXPECT_EQ(o.status, 2) << o.output;
      EXPECT_EQ(o.output.rfind("sges: --config: '" + file.string() + "': --" + f.key + ": ", 0), 0u)
          << o.output;
    }
  }
  EXPECT_GE(seen.size(), 30u);  // the walk covers the algorithms' fields (41 besides the seed)
  std::filesystem::remove_all(dir);
}

// sges train takes the trainer's options and every strategy's as flags too.
TEST(OptionFlags, TrainHasAFlagForEveryTrainerAndStrategyField) {
  const std::string help = sges_test::Sges("train --help").output;
  std::vector<OptionField> fields = rl::TrainerOptions::Description().fields();
  for (const Algorithm& a : Algorithms()) fields.insert(fields.end(), a.fields.begin(), a.fields.end());
  for (const OptionField& f : fields) {
    if (f.key == "seed") continue;
    EXPECT_TRUE(help.find("--" + f.key + " ") != std::string::npos ||
                help.find("--" + f.key + ",") != std::string::npos)
        << f.key;
  }
}

}  // namespace
}  // namespace sges
