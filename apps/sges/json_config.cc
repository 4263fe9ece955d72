#include "json_config.h"

#include <cctype>
#include <nlohmann/json.hpp>
#include <sstream>

namespace sges::cli {
namespace {

std::string Scalar(const nlohmann::json& v, const std::string& key) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_float()) return v.dump();
  throw JsonConfigError("has a value of unsupported type for option '" + key + "': " + v.dump());
}

}  // namespace

std::string JsonConfig::to_config(const CLI::App* app, bool default_also, bool, std::string) const {
  nlohmann::json out = nlohmann::json::object();
  for (const CLI::Option* opt : app->get_options()) {
    const std::string name = opt->get_single_name();
    if (name.empty() || name == "help" || name == "config") continue;
    if (opt->count() > 0) {
      const auto& results = opt->results();
      out[name] = results.size() == 1 ? nlohmann::json(results[0]) : nlohmann::json(results);
    } else if (default_also && !opt->get_default_str().empty()) {
      out[name] = opt->get_default_str();
    }
  }
  return out.dump(2) + "\n";
}

std::vector<CLI::ConfigItem> JsonConfig::from_config(std::istream& input) const {
  ++files_read_;
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(input);
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers out of range (found by fuzzing)
    throw JsonConfigError(std::string("is not valid JSON (") + e.what() + ")");
  }
  if (!doc.is_object() || !doc.contains("command") || !doc["command"].is_string()) {
    throw JsonConfigError("must be a JSON object with a \"command\" (such as \"run\") and its \"options\"");
  }
  const std::string command = doc["command"].get<std::string>();
  last_command_ = command;
  if (!doc.contains("options") || !doc["options"].is_object()) {
    throw JsonConfigError("has no \"options\" object");
  }
  doc = doc["options"];
  // The options still without a value take this file's (CLI11 has parsed the command line and the files
  // read before; it gives an option the first value it sees): note where their values come from.
  const CLI::App* sub = nullptr;
  try {
    sub = app_->get_subcommand(command);
  } catch (const CLI::OptionNotFound&) {  // not a command: CLI11 refuses the file's options
  }
  const std::string name = file(*app_);
  std::vector<CLI::ConfigItem> items;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    CLI::ConfigItem item;
    item.parents = {command};
    item.name = it.key();
    if (it.value().is_array()) {
      for (const auto& v : it.value()) item.inputs.push_back(Scalar(v, it.key()));
      // An empty list (bounds that are not given) is one empty text: CLI11 takes no item without a value.
      if (item.inputs.empty()) item.inputs.push_back("");
    } else if (it.value().is_object()) {
      throw JsonConfigError("has an object for option '" + it.key() + "' (expected a value or an array)");
    } else {
      item.inputs.push_back(Scalar(it.value(), it.key()));
    }
    if (sub != nullptr) {
      const CLI::Option* option = sub->get_option_no_throw("--" + item.name);
      // Under the option's own name, which messages use, also for an earlier name the file gives it by.
      if (option != nullptr && option->empty()) sources_.try_emplace("--" + option->get_single_name(), name);
    }
    items.push_back(std::move(item));
  }
  return items;
}

std::string JsonConfig::file(const CLI::App& app) const {
  const CLI::Option* option = app.get_config_ptr();
  if (option == nullptr || files_read_ < 1) return "";
  // CLI11 reads the --config files from the last given to the first.
  const auto& given = option->results();
  const auto at = static_cast<std::ptrdiff_t>(given.size()) - files_read_;
  return at >= 0 ? given[static_cast<std::size_t>(at)] : "";
}

std::string JsonConfig::FileOfFlagIn(const std::string& message,
                                     const std::vector<std::string>& field_flags) const {
  // The words that start with "--", each up to the end of the flag's name, then the fields' flags.
  std::vector<std::string> flags;
  for (std::size_t at = message.find("--"); at != std::string::npos; at = message.find("--", at + 2)) {
    if (at > 0 && message[at - 1] != ' ') continue;
    std::size_t end = at + 2;
    while (end < message.size() &&
           (std::isalnum(static_cast<unsigned char>(message[end])) || message[end] == '-'))
      ++end;
    if (end > at + 2) flags.push_back(message.substr(at, end - at));
  }
  flags.insert(flags.end(), field_flags.begin(), field_flags.end());
  // The first of them given a value decides, whether a file or the command line gave it.
  const CLI::App* sub = nullptr;
  try {
    if (!last_command_.empty()) sub = app_->get_subcommand(last_command_);
  } catch (const CLI::OptionNotFound&) {  // not a command: no option has a value from a file
  }
  for (const std::string& flag : flags) {
    const auto found = sources_.find(flag);
    if (found != sources_.end()) return found->second;
    const CLI::Option* option = sub == nullptr ? nullptr : sub->get_option_no_throw(flag);
    if (option != nullptr && option->count() > 0) return "";
  }
  return "";
}

std::string JsonConfig::Describe(const CLI::App& app, const CLI::ConfigError& error) const {
  const std::string name = file(app);
  const std::string what = error.what();
  std::string problem;
  if (dynamic_cast<const JsonConfigError*>(&error) != nullptr) {
    problem = what;
  } else if (const std::string extras = "INI was not able to parse "; what.rfind(extras, 0) == 0) {
    // An item CLI11 found no option for: "run.foo" is the option foo of sges run.
    const std::string item = what.substr(extras.size());
    const auto dot = item.find('.');
    problem = dot == std::string::npos
                  ? "has an unknown option '" + item + "'"
                  : "has an unknown option '" + item.substr(dot + 1) + "' for sges " + item.substr(0, dot);
  } else {
    problem = "is refused: " + what;
  }
  return (name.empty() ? std::string("the config file") : "'" + name + "'") + " " + problem;
}

}  // namespace sges::cli
