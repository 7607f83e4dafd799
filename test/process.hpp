#pragma once
// A child process of a workspace test: an installed executable with its output in a log file.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char ** environ;

namespace fabl_workspace_test
{

/// A child process, its stderr and stdout in a log file; SIGKILLed by the destructor if still running.
class Process
{
public:
  /// @p env: the environment (default: this process's own).
  Process(const std::vector<std::string> & args, const std::string & log, char ** env = environ)
  : log_(log)
  {
    std::vector<char *> argv;
    for (const auto & a : args) {argv.push_back(const_cast<char *>(a.c_str()));}
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), env) != 0) {pid_ = -1;}
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Process() {kill(SIGKILL);}
  Process(const Process &) = delete;
  Process & operator=(const Process &) = delete;

  bool started() const {return pid_ > 0;}
  /// Sends @p signal and waits for the process; its exit status, or -1.
  int kill(int signal)
  {
    if (pid_ <= 0) {return -1;}
    ::kill(pid_, signal);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }
  std::string log() const
  {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

private:
  pid_t pid_{-1};
  std::string log_;
};

}  // namespace fabl_workspace_test
