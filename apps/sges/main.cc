// The sges command line: a thin layer that parses flags and hands them to the library.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"
#include "json_config.h"
#include "parallel.h"
#include "sges/checkpoint.h"
#include "sges/config.h"
#include "sges/core/option_error.h"
#include "sges/driver.h"
#include "sges/session/run_files.h"
#include "sges_git_commit.h"

int main(int argc, char** argv) {
  sges::cli::ParallelScope parallel(&argc, &argv);  // MPI, when started by mpirun or srun
  CLI::App app{"sges: gradient-estimating evolution strategies (Self-Guided ES, IJCAI-20)", "sges"};
  app.set_version_flag("--version", std::string("sges ") + SGES_VERSION + " (" + SGES_GIT_COMMIT + ")");
  app.require_subcommand(1);
  auto config = std::make_shared<sges::cli::JsonConfig>(&app);
  app.config_formatter(config);
  app.allow_config_extras(CLI::config_extras_mode::error);
  app.set_config("--config", "", "Re-run from a config.json written by a run; flags given override it");
  sges::cli::CommandAction action;
  sges::cli::AddRunCommand(&app, &action);
  sges::cli::AddListCommand(&app, &action);
  sges::cli::AddTrainCommand(&app, &action);
  sges::cli::AddCompareCommand(&app, &action);
  // --resume PATH re-reads the run's own config.json (a comparison's compare.json), exactly as --config
  // would.
  std::vector<std::string> args(argv + 1, argv + argc);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments in reverse order
  bool config_from_resume = false;         // --config added for --resume: errors name --resume
  {
    std::string resume;
    bool has_config = false;
    for (size_t i = 0; i < args.size(); ++i) {
      if (args[i] == "--config" || args[i].rfind("--config=", 0) == 0) has_config = true;
      if (args[i] == "--resume" && i > 0) resume = args[i - 1];
      if (args[i].rfind("--resume=", 0) == 0) resume = args[i].substr(9);
    }
    if (!resume.empty() && !has_config && !args.empty()) {
      const std::string& command = args.back();
      const std::string config = command == "train"     ? resume + "/config.json"
                                 : command == "compare" ? resume + "/compare.json"
                                                        : sges::RunFiles::ForRun(resume).config;
      std::error_code error;
      if (!std::filesystem::exists(config, error)) {
        std::cerr << "sges: --resume: '" << resume << "' holds nothing to resume (no " << config << ")\n";
        return 2;
      }
      args.insert(args.begin(), config);
      args.insert(args.begin() + 1, "--config");
      config_from_resume = true;
    }
  }
  // Names the config file that gave the value a message refuses ("--config: 'c.json': "), if one did; a
  // refusal of the library's names its fields, traced to the flags that set them.
  const auto from_file = [&config, &config_from_resume](const std::string& message,
                                                        const std::vector<std::string>& flags = {}) {
    const std::string file = config->FileOfFlagIn(message, flags);
    if (file.empty()) return std::string();
    return std::string(config_from_resume ? "--resume: '" : "--config: '") + file + "': ";
  };
  try {
    app.parse(args);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ConfigError& e) {  // a config file that is not one, or has an unknown option
    std::cerr << "sges: " << (config_from_resume ? "--resume: " : "--config: ") << config->Describe(app, e)
              << "\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    std::cerr << "sges: " << from_file(e.what()) << e.what() << "\n";
    std::cerr << "Run with --help for usage.\n";
    return 2;
  }
  if (!config->last_command().empty() && !app.got_subcommand(config->last_command())) {
    std::cerr << "sges: --config: '" << config->file(app) << "' is for 'sges " << config->last_command()
              << "', not this command\n";
    return 2;
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    if (sub->get_name() == "compare" && sges::cli::NumRanks() > 1) {
      std::cerr << "sges: compare runs its grid on threads (--threads), not on MPI ranks; start it without "
                   "mpirun\n";
      return 2;
    }
  }
  // On every rank (each read the same files), so that a message names the file under MPI too.
  const auto describe = [&from_file](std::exception_ptr error) -> std::pair<int, std::string> {
    try {
      std::rethrow_exception(std::move(error));
    } catch (const sges::cli::UsageError& e) {
      return {2, "sges: " + from_file(e.what()) + e.what()};
    } catch (const sges::CheckpointError& e) {
      // Bad input too, but not an option: the message starts with the checkpoint's path.
      return {2, "sges: " + std::string(e.what())};
    } catch (const sges::OptionError& e) {
      // A refusal of the library's names its field's key, which is the flag that set it.
      const std::string flag = "--" + (e.key().empty() ? e.field() : e.key());
      std::vector<std::string> flags = {flag};
      if (e.reason().find("the dimension n") != std::string::npos) flags.push_back("--dim");
      return {2, "sges: " + from_file(e.what(), flags) + flag + ": " + e.what()};
    } catch (const std::invalid_argument& e) {
      return {2, "sges: " + from_file(e.what()) + e.what()};
    } catch (const sges::RunError& e) {
      return {1, std::string("sges: run failed: ") + e.what()};
    } catch (const std::exception& e) {
      return {1, std::string("sges: error: ") + e.what()};
    } catch (...) {
      return {1, "sges: error: unknown exception"};
    }
  };
  return action ? sges::cli::RunCommand(action, describe) : 2;
}
