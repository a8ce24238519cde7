#include "common/process.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/config/text_config.h"
#include "common/error.h"

extern char** environ;

namespace qs {
namespace {

// posix_spawn with the file actions given (destroyed here), default signal handling and no
// signal blocked in the child.
pid_t Spawn(const std::vector<std::string>& argv, posix_spawn_file_actions_t* actions) {
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], actions, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw IoError("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

pid_t SpawnLogged(const std::vector<std::string>& argv, const std::string& log_path) {
  if (argv.empty()) throw IoError("cannot start a process without a program");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  return Spawn(argv, &actions);
}

pid_t SpawnWithOutput(const std::vector<std::string>& argv, int stdout_fd, int stderr_fd) {
  if (argv.empty()) throw IoError("cannot start a process without a program");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (stdout_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stdout_fd, 1);
  if (stderr_fd >= 0) posix_spawn_file_actions_adddup2(&actions, stderr_fd, 2);
  return Spawn(argv, &actions);
}

int RunToCompletion(const std::vector<std::string>& argv, std::string* output) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return -1;
  pid_t pid = -1;
  try {
    pid = SpawnWithOutput(argv, fds[1], fds[1]);
  } catch (const IoError&) {
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    out.append(buf, static_cast<size_t>(n));
  }
  close(fds[0]);
  if (output) *output = out;
  if (pid < 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void SetNiceness(int nice) {
  RequireRange("--nice", nice, 0, 19);
  if (nice > 0 && setpriority(PRIO_PROCESS, 0, nice) != 0)
    throw IoError(std::string("--nice: setpriority failed: ") + std::strerror(errno));
}

}  // namespace qs
