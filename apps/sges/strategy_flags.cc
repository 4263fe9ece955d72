#include "strategy_flags.h"

namespace sges::cli {
namespace {

// The field's check as a CLI11 validator: the message is the library's refusal, which names the field.
CLI::Validator FieldValidator(const OptionField& field) {
  return CLI::Validator(
      [field](std::string& text) -> std::string {
        try {
          field.Parse(text);
        } catch (const OptionError& e) {
          // A key several options types share (--warmup) is named without a type.
          return e.type().empty() ? e.field() + " = " + e.value() + " " + e.reason() : std::string(e.what());
        }
        return "";
      },
      field.Accepted());
}

}  // namespace

void OptionFlags::Add(CLI::App* app, const std::vector<OptionField>& fields,
                      const std::set<std::string>& skip, const std::map<std::string, std::string>& defaults) {
  for (const OptionField& field : fields) {
    if (skip.count(field.key) > 0) continue;
    bool known = false;
    for (const auto& f : flags_) known = known || f->field.key == field.key;
    if (known) continue;
    auto flag = std::make_unique<Flag>();
    flag->field = field;
    std::string name = "--" + field.key;
    for (const std::string& alias : field.aliases)
      name += ",--" + alias;  // renamed: the old flag still works
    const auto given_default = defaults.find(field.key);
    const std::string shown =
        given_default != defaults.end() ? given_default->second : ToText(field.default_value);
    if (field.kind == OptionKind::kBool) {
      flag->option =
          app->add_flag(name + ",!--no-" + field.key, flag->on, field.doc + " (default " + shown + ")")
              ->check(FieldValidator(field));
    } else {
      flag->option = app->add_option(name, flag->text, field.doc)->default_str(shown);
      if (field.kind == OptionKind::kChoice) {
        flag->option->check(CLI::IsMember(field.choices));
      } else if (field.kind == OptionKind::kNumbers) {
        // "--lower 1,2,3", or a config file's array [1, 2, 3]: one text, "1,2,3", for the field to parse.
        flag->option->type_name("LIST")
            ->delimiter(',')
            ->multi_option_policy(CLI::MultiOptionPolicy::Join)
            ->expected(1)
            ->check(FieldValidator(field));
      } else {
        flag->option->type_name(field.kind == OptionKind::kDouble ? "FLOAT" : "INT")
            ->check(FieldValidator(field));
      }
    }
    flags_.push_back(std::move(flag));
  }
}

std::map<std::string, OptionValue> OptionFlags::Given() const {
  std::map<std::string, OptionValue> values;
  for (const auto& f : flags_) {
    if (f->option->count() == 0) continue;
    values[f->field.key] = f->field.kind == OptionKind::kBool ? OptionValue(f->on) : f->field.Parse(f->text);
  }
  return values;
}

std::vector<std::string> OptionFlags::keys() const {
  std::vector<std::string> out;
  for (const auto& f : flags_) out.push_back(f->field.key);
  return out;
}

std::vector<OptionField> AllAlgorithmFields() {
  std::vector<OptionField> out;
  std::set<std::string> seen;
  for (const auto& e : Algorithms()) {
    for (const auto& f : e.fields) {
      if (seen.insert(f.key).second) {
        out.push_back(f);
        continue;
      }
      for (auto& known : out) {
        if (known.key == f.key && known.owner != f.owner) known.owner.clear();  // shared by several types
      }
    }
  }
  return out;
}

void AddAlgoFlag(CLI::App* app, std::string* algo) {
  std::vector<std::string> names;
  for (const auto& e : Algorithms()) names.push_back(e.name);
  app->add_option("--algo", *algo, "Algorithm: " + AlgorithmNames())
      ->capture_default_str()
      ->check(CLI::IsMember(names));
}

}  // namespace sges::cli
