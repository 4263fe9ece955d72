// Lets CLI11 read options from a JSON file, so that a run's config.json re-runs it with one command.
#pragma once

#include <CLI/CLI.hpp>
#include <istream>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sges::cli {

/// A config file that cannot be read as one; its message is a predicate of the file ("is not valid JSON").
class JsonConfigError : public CLI::ConfigError {
 public:
  /// Takes the predicate, such as "has no \"options\" object".
  explicit JsonConfigError(std::string problem) : CLI::ConfigError(std::move(problem)) {}
};

/// A CLI11 config formatter for the config.json files that runs write.
///
/// The file is {"command": "run", "options": {"flag-name": value, ...}, ...}: the options go to that
/// subcommand, and other top-level keys describe the run and are ignored. Values may be strings,
/// numbers, booleans or arrays of them. An unknown option is an error (CLI11's config extras).
class JsonConfig : public CLI::Config {
 public:
  /// Reads files for app (which must outlive it), noting which of its options each file gives a value.
  explicit JsonConfig(const CLI::App* app) : app_(app) {}
  std::string to_config(const CLI::App* app, bool default_also, bool write_description,
                        std::string prefix) const override;
  std::vector<CLI::ConfigItem> from_config(std::istream& input) const override;
  /// Returns the "command" of the last file read ("" if none was read).
  const std::string& last_command() const { return last_command_; }
  /// Returns the path of the last file read, as given to app's config option ("" if none was read).
  std::string file(const CLI::App& app) const;
  /// Returns what is wrong with the file being read when error was thrown, naming the file: "'c.json' is not
  /// valid JSON (...)", "'c.json' has an unknown option 'foo' for sges run".
  std::string Describe(const CLI::App& app, const CLI::ConfigError& error) const;
  /// Returns the file that gave its value to the flag an error message names first ("--dim: -3 must be >= 1",
  /// "Could not convert: --dim = abc"), as given to app's config option; "" if the command line gave it
  /// (it takes precedence over the files). Flags no one gave a value are passed over, then field_flags are
  /// looked at: the flag of a library refusal's key (OptionError::key, "--sigma" for "GradientEsOptions:
  /// sigma = nan ..."). "" if none of them was given a value.
  std::string FileOfFlagIn(const std::string& message,
                           const std::vector<std::string>& field_flags = {}) const;

 private:
  const CLI::App* app_;
  mutable std::string last_command_;
  mutable int files_read_ = 0;
  mutable std::map<std::string, std::string> sources_;  // "--dim" -> the file that gave its value
};

}  // namespace sges::cli
