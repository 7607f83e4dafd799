#pragma once
// A child process of a workspace test: an installed executable with its output in a log file.

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char ** environ;

namespace fabl_workspace_test
{

/// A child process, its stderr and stdout in a log file; SIGKILLed by the destructor if still running,
/// and by the kernel if the test process dies first (an aborted test leaves no node, bridge or simulator
/// behind to disturb the tests after it).
class Process
{
public:
  /// @p env: the environment (default: this process's own).
  Process(const std::vector<std::string> & args, const std::string & log, char ** env = environ)
  : log_(log)
  {
    // Everything the child needs is made before fork(): the test process has DDS threads, and the child
    // may only make async-signal-safe calls until it execs.
    std::vector<char *> argv;
    for (const auto & a : args) {argv.push_back(const_cast<char *>(a.c_str()));}
    argv.push_back(nullptr);
    // A missing or non-executable program is not started (as posix_spawn said): the test fails at
    // started(), not at a timeout waiting for a process that exited with 127.
    if (args.empty() || ::access(argv[0], X_OK) != 0) {return;}
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      // PR_SET_PDEATHSIG follows the thread that forked: workspace tests start their processes from the
      // test's own (main) thread, which outlives them.
      if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) {::_exit(127);}
      const int fd = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd < 0 || ::dup2(fd, 1) < 0 || ::dup2(fd, 2) < 0) {::_exit(127);}
      ::execve(argv[0], argv.data(), env);
      ::_exit(127);
    }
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
  /// Its log, and whether it is still running or how it ended: a failed wait says whether the process hung
  /// or died.
  std::string log()
  {
    std::ifstream in(log_);
    std::stringstream s;
    s << in.rdbuf();
    s.clear();   // an empty log sets failbit, which would swallow the lines below: the case they are for
    if (pid_ > 0) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == 0) {
        s << "[test: process " << pid_ << " still running]\n";
      } else if (r == pid_) {
        pid_ = -1;
        if (WIFEXITED(status)) {s << "[test: process exited with " << WEXITSTATUS(status) << "]\n";}
        if (WIFSIGNALED(status)) {s << "[test: process killed by signal " << WTERMSIG(status) << "]\n";}
      }
    }
    return s.str();
  }

private:
  pid_t pid_{-1};
  std::string log_;
};

}  // namespace fabl_workspace_test
