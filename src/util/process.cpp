#include "util/process.h"

#include <signal.h>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "util/interrupt.h"

extern char** environ;

namespace tt::util {

namespace {

// Starts the child with its stdout on the write end of `pipeFds`; returns its pid.
pid_t spawnWithPipe(const std::vector<std::string>& argv, const int pipeFds[2]) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipeFds[0]);
  posix_spawn_file_actions_addclose(&actions, pipeFds[1]);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

// The child's stdout to its end. A signal caught meanwhile (util/interrupt.h) is passed on to
// the child once, so it stops too.
std::string readAll(int fd, pid_t pid) {
  std::string out;
  char buf[4096];
  bool passedOn = false;
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n > 0) out.append(buf, size_t(n));
    else if (n == 0 || errno != EINTR) break;
    if (interrupted() && !passedOn) ::kill(pid, interruptSignal()), passedOn = true;
  }
  return out;
}

int waitFor(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1;
}

}  // namespace

ChildOutput runChild(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::runtime_error("runChild: no program");
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("cannot make a pipe: " + std::string(std::strerror(errno)));
  pid_t pid = 0;
  try {
    pid = spawnWithPipe(argv, fds);
  } catch (...) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw;
  }
  ::close(fds[1]);
  ChildOutput child;
  child.out = readAll(fds[0], pid);
  ::close(fds[0]);
  child.exitCode = waitFor(pid);
  return child;
}

}  // namespace tt::util
