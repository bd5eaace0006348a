#pragma once
/// Runs a binary (rmpbench) as a child process for the CLI tests: stdout and stderr go to files
/// in a scratch folder, the result is the exit code (128 + signal when killed) and both streams.
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace rmpbench::test {

struct Result {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Starts `bin args...` with stdout/stderr to io_dir/stdout and io_dir/stderr; returns its pid.
/// `before_exec` runs in the child just before the exec (e.g. to set its signal state).
inline pid_t startChild(const char* bin, const std::vector<std::string>& args,
                        const std::string& io_dir,
                        const std::function<void()>& before_exec = nullptr) {
  const std::string out = io_dir + "/stdout", err = io_dir + "/stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (!std::freopen(out.c_str(), "w", stdout) || !std::freopen(err.c_str(), "w", stderr))
      ::_exit(127);
    if (before_exec) before_exec();
    std::vector<char*> argv = {const_cast<char*>(bin)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(bin, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits for a child of startChild and reads its streams.
inline Result waitChild(pid_t pid, const std::string& io_dir) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(io_dir + "/stdout");
  r.err = slurp(io_dir + "/stderr");
  return r;
}

inline Result runChild(const char* bin, const std::vector<std::string>& args,
                       const std::string& io_dir) {
  return waitChild(startChild(bin, args, io_dir), io_dir);
}

}  // namespace rmpbench::test
