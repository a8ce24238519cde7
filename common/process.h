// Child processes with their output in a log file: how qs-train starts its learner and actors,
// qs-bench train starts qs-train, and the integration tests start the binaries.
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

}  // namespace qs
