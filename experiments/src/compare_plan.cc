#include "sges/experiments/compare_plan.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <set>
#include <type_traits>

#include "sges/core/format.h"

namespace sges::experiments {
namespace {

std::vector<std::string> SplitCommas(const std::string& flag, const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty()) throw SettingsError(flag + ": empty item in '" + text + "'");
    items.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

std::uint64_t ParseSeed(const std::string& flag, const std::string& text) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) {
    throw SettingsError(flag + ": '" + text + "' is not a non-negative integer");
  }
  return value;
}

template <typename T>
void RejectDuplicates(const std::string& flag, const std::vector<T>& items, const std::string& text) {
  std::set<T> seen;
  for (const auto& item : items) {
    if (!seen.insert(item).second) throw SettingsError(flag + ": duplicate item in '" + text + "'");
  }
}

bool Contains(const std::vector<std::string>& v, const std::string& x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

// Parses text as a comma list of distinct positive numbers of type T (finite, and whole for an integral T);
// an item that is not one is refused naming it.
template <typename T>
std::vector<T> ParsePositives(const std::string& flag, const std::string& text) {
  std::vector<T> values;
  for (const auto& item : SplitCommas(flag, text)) {
    T value = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (ec != std::errc() || end != item.data() + item.size() || !std::isfinite(static_cast<double>(value)) ||
        value <= 0) {
      throw SettingsError(flag + ": '" + item + "' is not a positive " +
                          (std::is_integral_v<T> ? "integer" : "number"));
    }
    values.push_back(value);
  }
  RejectDuplicates(flag, values, text);
  return values;
}

// How the report and the figures show an algorithm: its name in the paper and its colour.
struct AlgoLook {
  const char* algo;
  const char* title;
  const char* color;
};

constexpr AlgoLook kAlgoLooks[] = {{"es", "Vanilla ES", "#555555"},
                                   {"ges", "Guided ES", "#1f77b4"},
                                   {"sges", "SGES", "#d62728"},
                                   {"asebo", "ASEBO", "#2ca02c"},
                                   {"cmaes", "CMA-ES", "#9467bd"},
                                   {"sep-cmaes", "sep-CMA-ES", "#8c564b"},
                                   {"ipop-cmaes", "IPOP-CMA-ES", "#e377c2"},
                                   {"bipop-cmaes", "BIPOP-CMA-ES", "#17becf"}};

const AlgoLook* FindLook(const std::string& algo) {
  for (const AlgoLook& look : kAlgoLooks) {
    if (algo == look.algo) return &look;
  }
  return nullptr;
}

}  // namespace

bool HasLearningRate(const std::string& algo) { return algo.find("cmaes") == std::string::npos; }

std::string AlgoTitle(const std::string& algo) {
  const AlgoLook* look = FindLook(algo);
  return look ? look->title : algo;
}

std::string AlgoColor(const std::string& algo) {
  const AlgoLook* look = FindLook(algo);
  return look ? look->color : "#ff7f0e";
}

std::string FuncTitle(const std::string& func) {
  std::string title = func;
  if (!title.empty()) title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(title[0])));
  return title;
}

std::string ToString(RunKind kind) {
  switch (kind) {
    case RunKind::kLrTrial:
      return "lr-trial";
    case RunKind::kGrid:
      return "grid";
    case RunKind::kVariance:
      return "variance";
    case RunKind::kSubspace:
      return "k";
  }
  return InvalidEnumName("RunKind", static_cast<int>(kind));
}

std::string RunSpec::CsvPath() const {
  const std::string dir = "runs/" + func + "/";
  const std::string s = std::to_string(seed);
  switch (kind) {
    case RunKind::kLrTrial:
      return dir + "lr-trials/" + algo + "-lr" + Str(lr_ref) + "-" + s + ".csv";
    case RunKind::kGrid:
      return dir + algo + "-" + s + ".csv";
    case RunKind::kVariance:
      return dir + "variance/" + algo + "-" + s + ".csv";
    case RunKind::kSubspace:
      return dir + "k/" + algo + "-k" + std::to_string(k) + "-" + s + ".csv";
  }
  return dir + "unknown.csv";
}

std::string RunSpec::Label() const {
  std::string label = func + " " + algo + " seed " + std::to_string(seed);
  if (HasLearningRate(algo)) label += " lr " + Str(lr_ref);
  if (kind == RunKind::kLrTrial) label += " (lr trial)";
  if (kind == RunKind::kVariance) label += " (variance probe)";
  if (kind == RunKind::kSubspace) label += " (k " + std::to_string(k) + ")";
  return label;
}

std::vector<RunSpec> FirstPhaseRuns(const CompareSettings& s) {
  std::vector<RunSpec> runs;
  // The CMA-ES runs are the longest by far: hand them out first so that the short ones fill the gaps.
  for (const auto& func : s.funcs) {
    for (const auto& algo : s.algos) {
      if (HasLearningRate(algo)) continue;
      for (auto seed : s.seeds) runs.push_back({RunKind::kGrid, func, algo, seed, 0.0, s.k, false});
    }
  }
  for (const auto& func : s.funcs) {
    for (const auto& algo : s.algos) {
      if (!HasLearningRate(algo)) continue;
      for (double lr : s.lr_refs)
        runs.push_back({RunKind::kLrTrial, func, algo, s.seeds.front(), lr, s.k, false});
    }
  }
  return runs;
}

std::vector<RunSpec> SecondPhaseRuns(
    const CompareSettings& s,
    const std::function<double(const std::string&, const std::string&)>& lr_ref_of) {
  std::vector<RunSpec> runs;
  for (const auto& func : s.funcs) {
    for (const auto& algo : s.algos) {
      if (!HasLearningRate(algo)) continue;
      for (std::size_t i = 1; i < s.seeds.size(); ++i) {
        runs.push_back({RunKind::kGrid, func, algo, s.seeds[i], lr_ref_of(func, algo), s.k, false});
      }
    }
  }
  if (!Contains(s.funcs, "sphere")) return runs;
  if (s.variance_repeats >= 2) {
    for (const char* algo : {"es", "sges"}) {
      if (!Contains(s.algos, algo)) continue;
      for (auto seed : s.seeds) {
        runs.push_back({RunKind::kVariance, "sphere", algo, seed, lr_ref_of("sphere", algo), s.k, true});
      }
    }
  }
  if (Contains(s.algos, "sges")) {
    for (int k : s.ks) {
      if (k == s.k) continue;  // the grid's own runs
      for (auto seed : s.seeds) {
        runs.push_back({RunKind::kSubspace, "sphere", "sges", seed, lr_ref_of("sphere", "sges"), k, false});
      }
    }
  }
  return runs;
}

std::vector<std::string> ParseNameList(const std::string& flag, const std::string& text) {
  auto items = SplitCommas(flag, text);
  RejectDuplicates(flag, items, text);
  return items;
}

std::string JoinNames(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& i : items) text += (text.empty() ? "" : ",") + i;
  return text;
}

std::vector<std::uint64_t> ParseSeedList(const std::string& flag, const std::string& text) {
  std::vector<std::uint64_t> seeds;
  for (const auto& item : SplitCommas(flag, text)) {
    const std::size_t dots = item.find("..");
    if (dots == std::string::npos) {
      seeds.push_back(ParseSeed(flag, item));
      continue;
    }
    const std::uint64_t first = ParseSeed(flag, item.substr(0, dots));
    const std::uint64_t last = ParseSeed(flag, item.substr(dots + 2));
    if (last < first) throw SettingsError(flag + ": empty range '" + item + "'");
    if (last - first >= 10000) throw SettingsError(flag + ": range '" + item + "' has more than 10000 seeds");
    for (std::uint64_t seed = first;; ++seed) {
      seeds.push_back(seed);
      if (seed == last) break;
    }
  }
  RejectDuplicates(flag, seeds, text);
  return seeds;
}

std::vector<double> ParsePositiveList(const std::string& flag, const std::string& text) {
  return ParsePositives<double>(flag, text);
}

std::vector<int> ParsePositiveIntList(const std::string& flag, const std::string& text) {
  return ParsePositives<int>(flag, text);
}

}  // namespace sges::experiments
