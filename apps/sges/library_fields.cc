#include "library_fields.h"

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <string_view>
#include <utility>

namespace sges::cli {
namespace {

// A field of a library message: the message starts with "context: ", and names the field as "field = ..."
// or "field (alias) ..."; an empty field stands for the message as a whole ("step: unknown value 'x'").
struct FieldFlag {
  std::string_view context;
  std::string_view field;
  std::string_view flag;
};

// The option structs that StrategyConfig (registry.cc), sges run and sges train fill from flags, and the
// parsers and factories of their named values.
constexpr FieldFlag kFieldFlags[] = {
    {"GradientEsOptions", "sigma", "--sigma"},
    {"GradientEsOptions", "num_directions", "--pop"},
    {"GradientEsOptions", "num_elite", "--elite"},
    {"GradientEsOptions", "normalization", "--normalization"},
    {"GradientEsOptions", "noise_table_size", "--noise-table"},
    {"GradientEsOptions", "the dimension n", "--dim"},
    {"GradientEs", "noise table", "--noise-table"},
    {"NoiseTable", "size", "--noise-table"},
    {"StepOptions", "kind", "--step"},
    {"StepOptions", "learning_rate", "--lr"},
    {"StepOptions", "momentum", "--momentum"},
    {"SelfGuidedOptions", "subspace_dim", "--k"},
    {"SelfGuidedOptions", "warmup", "--warmup"},
    {"SelfGuidedOptions", "exploration", "--exploration"},
    {"SelfGuidedOptions", "alpha_min", "--alpha-min"},
    {"SelfGuidedOptions", "alpha_max", "--alpha-max"},
    {"SelfGuidedOptions", "delta", "--delta"},
    {"SelfGuidedOptions", "alpha0", "--alpha0"},
    {"SelfGuidedOptions", "the dimension n", "--dim"},
    {"GuidedOptions", "subspace_dim", "--k"},
    {"GuidedOptions", "warmup", "--warmup"},
    {"GuidedOptions", "alpha", "--ges-alpha"},
    {"GuidedOptions", "the dimension n", "--dim"},
    {"AseboSamplerOptions", "subspace_dim", "--k"},
    {"AseboSamplerOptions", "warmup", "--warmup"},
    {"AseboSamplerOptions", "threshold", "--asebo-threshold"},
    {"AseboSamplerOptions", "min_components", "--asebo-min-components"},
    {"AseboSamplerOptions", "alpha0", "--asebo-alpha0"},
    {"AseboSamplerOptions", "truncation", "--asebo-truncation"},
    {"AseboSamplerOptions", "ratio", "--asebo-ratio"},
    {"AseboSamplerOptions", "complement", "--asebo-complement"},
    {"AseboSamplerOptions", "the dimension n", "--dim"},
    {"CmaesOptions", "population", "--cmaes-pop"},
    {"CmaesOptions", "sigma0", "--sigma"},
    {"CmaesOptions", "eigen_gap", "--eigen-gap"},
    {"CmaesOptions", "threads", "--cmaes-threads"},
    {"CmaesOptions", "max_condition", "--cmaes-max-cond"},
    {"step", "", "--step"},
    {"exploration", "", "--exploration"},
    {"normalization", "", "--normalization"},
    {"asebo ratio", "", "--asebo-ratio"},
    {"asebo complement", "", "--asebo-complement"},
    {"algo", "", "--algo"},
    {"function", "", "--func"},
    {"MakeEnvironment", "", "--env"},
};

// Returns where rest names field (as a whole word followed by " =" or " ("), or npos.
std::size_t FieldAt(std::string_view rest, std::string_view field) {
  for (std::size_t at = rest.find(field); at != std::string_view::npos; at = rest.find(field, at + 1)) {
    const bool starts = at == 0 || rest[at - 1] == ' ' || rest[at - 1] == '(' || rest[at - 1] == '[';
    const std::string_view after = rest.substr(at + field.size());
    if (starts && (after.starts_with(" =") || after.starts_with(" ("))) return at;
  }
  return std::string_view::npos;
}

}  // namespace

std::vector<std::string> FlagsOfFieldsIn(const std::string& message) {
  const std::string_view text(message);
  std::vector<std::pair<std::size_t, std::string_view>> named;  // (where, flag)
  // Every "context: " of the message, so that a library message behind a prefix of the CLI's is read too
  // ("--algos es with --k 20: GradientEsOptions: ...").
  for (std::size_t begin = 0, colon = text.find(": "); colon != std::string_view::npos;
       begin = colon + 2, colon = text.find(": ", begin)) {
    const std::string_view context = text.substr(begin, colon - begin);
    const std::string_view rest = text.substr(colon + 2);
    for (const FieldFlag& f : kFieldFlags) {
      if (f.context != context) continue;
      const std::size_t at = f.field.empty() ? 0 : FieldAt(rest, f.field);
      if (at != std::string_view::npos) named.emplace_back(colon + 2 + at, f.flag);
    }
  }
  std::stable_sort(named.begin(), named.end());
  std::vector<std::string> flags;
  for (const auto& [at, flag] : named) {
    if (std::find(flags.begin(), flags.end(), flag) == flags.end()) flags.emplace_back(flag);
  }
  return flags;
}

std::string RefusalPrefix(const std::string& message) {
  std::string prefix;
  for (const std::string& flag : FlagsOfFieldsIn(message)) {
    bool mentioned = false;  // as a whole flag: "--k" in "--k 20" but not in "--k-max"
    for (std::size_t at = message.find(flag); at != std::string::npos && !mentioned;
         at = message.find(flag, at + 1)) {
      const std::size_t end = at + flag.size();
      mentioned = end == message.size() || !(std::isalnum(static_cast<unsigned char>(message[end])) ||
                                             message[end] == '-' || message[end] == '_');
    }
    if (!mentioned) prefix += (prefix.empty() ? "" : ", ") + flag;
  }
  if (!prefix.empty()) return prefix + ": ";
  return message.starts_with("--") ? "" : "invalid option: ";  // "--cmaes-pop: 1 must be ..." names its flag
}

}  // namespace sges::cli
