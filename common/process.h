// Child processes with their output in a log file: how qs-train starts its learner and actors,
// qs-bench train starts qs-train, and the integration tests start the binaries. Or with their
// output on descriptors the caller gives (a pipe, a file): how the tests read what a child says.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace qs {

// Starts argv[0] with argv, its stdout and stderr appended to log_path (created if missing).
// The child starts with default signal handling and no signal blocked, whatever the caller
// blocks (qs-train waits for SIGINT/SIGTERM itself; that must not leak into its children).
// Returns the pid; IoError if the process cannot be started.
pid_t SpawnLogged(const std::vector<std::string>& argv, const std::string& log_path);

// Starts argv[0] with argv, its stdout on stdout_fd and its stderr on stderr_fd (descriptors
// above 2, e.g. a pipe's write end; the same one for both merges them; -1 keeps the caller's),
// signals as for SpawnLogged. The caller closes its descriptors after the call; open them
// close-on-exec (pipe2, O_CLOEXEC) so no child holds them but as its stdout or stderr.
// Returns the pid; IoError if the process cannot be started.
pid_t SpawnWithOutput(const std::vector<std::string>& argv, int stdout_fd, int stderr_fd);

// Runs argv (argv[0] a path) to completion; returns its exit code (-1 if it could not start or
// died of a signal); stdout and stderr together go to *output when given.
int RunToCompletion(const std::vector<std::string>& argv, std::string* output = nullptr);

// A binary's --nice N (0..19, ConfigError naming the flag otherwise): lowers this thread's
// scheduling priority. Call it before any thread starts: Linux's niceness is per thread, and the
// threads created later (OpenMP's, DDS's, the evaluation's) inherit it. IoError if refused.
void SetNiceness(int nice);

}  // namespace qs
