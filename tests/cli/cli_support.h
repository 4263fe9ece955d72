// Helpers for the end-to-end tests that run the sges binary (SGES_CLI_PATH) as a child process.
#pragma once

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace sges_test {

/// The exit status and the combined stdout and stderr of one command.
struct Outcome {
  int status;          ///< Exit status, or -1 if the process did not exit normally.
  std::string output;  ///< What it wrote to stdout and stderr.
};

/// Returns the whole content of the file at path (empty if it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

/// Runs `sges args` through the shell (after prelude, shell commands such as a ulimit) and captures its
/// output.
inline Outcome Sges(const std::string& args, const std::string& prelude = "") {
  const std::string cmd = prelude + " " + std::string(SGES_CLI_PATH) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t got = fread(buf, 1, sizeof(buf), pipe)) out.append(buf, got);
  const int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

/// Returns success if o is a usage error, exit status 2, whose output says text.
inline ::testing::AssertionResult ExitsTwoSaying(const Outcome& o, const std::string& text) {
  if (o.status == 2 && o.output.find(text) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "exit status " << o.status << ", expected 2 with output saying '" << text << "'; the output:\n"
         << o.output;
}

/// Starts sges with args (no shell), its output to /dev/null, with env_overrides set in its environment.
inline pid_t SpawnSges(std::vector<std::string> args,
                       const std::map<std::string, std::string>& env_overrides = {}) {
  std::string bin = SGES_CLI_PATH;
  std::vector<char*> argv{bin.data()};
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    if (!env_overrides.count(entry.substr(0, entry.find('=')))) env_strings.push_back(entry);
  }
  for (const auto& [name, value] : env_overrides) env_strings.push_back(name + "=" + value);
  std::vector<char*> envp;
  for (std::string& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, bin.c_str(), &actions, nullptr, argv.data(), envp.data()), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

/// Waits for pid; returns its exit status, or 128 + the signal that ended it.
inline int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace sges_test
