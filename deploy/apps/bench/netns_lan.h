// Several "hosts" on one machine, for qs-bench --link-rate and the multi-host integration tests:
// Linux network namespaces (root only).
//
// Topology: a star. Each host namespace has one veth interface, eth0, at 198.18.0.<i+1>/24 (the
// benchmarking range 198.18.0.0/15, docs/design.md §5); its peer end sits in a fourth namespace,
// "<prefix>-sw", enslaved to a bridge. A bridge rather than one veth pair per actor to the learner
// because it is what a LAN looks like: every host has a single interface (which the multihost
// profile binds by name) and reaches every other host on one subnet, so cutting one host's link
// leaves the others untouched and needs no routes. No interface is created in the caller's
// namespace, so concurrent test processes (names carry their pid) cannot collide.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/process.h"  // RunToCompletion

namespace qs {

// The absolute path of tool in $PATH or the sbin folders (root's tools may be outside a user's
// PATH); "" if none.
inline std::string FindTool(const std::string& tool) {
  std::string dirs = getenv("PATH") ? getenv("PATH") : "";
  dirs += ":/usr/sbin:/sbin:/usr/bin:/bin";
  std::istringstream in(dirs);
  for (std::string dir; std::getline(in, dir, ':');) {
    if (dir.empty()) continue;
    const std::filesystem::path p = std::filesystem::path(dir) / tool;
    if (access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// A LAN of namespaces, torn down by the destructor (processes still inside are SIGKILLed first,
// so a failed ASSERT leaves nothing behind). Construct through Create.
class NetnsLan {
 public:
  // Namespaces "<prefix>-sw" and "<prefix>-h<i>" for i < hosts. Returns nullptr and sets *why
  // when they cannot be made (not root, no iproute2, no namespace or veth support): the caller
  // skips. prefix should carry the pid; stale LANs of dead test processes are removed first.
  static std::unique_ptr<NetnsLan> Create(const std::string& prefix, int hosts, std::string* why) {
    if (geteuid() != 0) {
      *why = "needs root to create network namespaces (ip netns add)";
      return nullptr;
    }
    const std::string ip = FindTool("ip");
    if (ip.empty()) {
      *why = "needs iproute2's ip in PATH";
      return nullptr;
    }
    RemoveStale(ip);
    std::unique_ptr<NetnsLan> lan(new NetnsLan(ip));
    std::string out;
    auto step = [&](std::vector<std::string> args) {
      args.insert(args.begin(), ip);
      if (RunToCompletion(args, &out) == 0) return true;
      std::string cmd;
      for (const auto& a : args) cmd += " " + a;
      *why = "cannot build the namespace LAN:" + cmd + ": " + out;
      return false;
    };
    const std::string sw = prefix + "-sw";
    if (!step({"netns", "add", sw})) return nullptr;
    lan->names_.push_back(sw);
    if (!step({"-n", sw, "link", "add", "br0", "type", "bridge"}) || !step({"-n", sw, "link", "set", "br0", "up"})) {
      return nullptr;
    }
    for (int i = 0; i < hosts; ++i) {
      const std::string ns = prefix + "-h" + std::to_string(i);
      const std::string port = "port" + std::to_string(i);
      if (!step({"netns", "add", ns})) return nullptr;
      lan->names_.push_back(ns);
      lan->hosts_.push_back(ns);
      if (!step({"link", "add", "eth0", "netns", ns, "type", "veth", "peer", "name", port, "netns", sw}) ||
          !step({"-n", sw, "link", "set", port, "master", "br0", "up"}) ||
          !step({"-n", ns, "addr", "add", lan->address(i) + "/24", "dev", "eth0"}) ||
          !step({"-n", ns, "link", "set", "eth0", "up"}) ||
          // Loopback too: a host's processes reach each other (and themselves) through it.
          !step({"-n", ns, "link", "set", "lo", "up"})) {
        return nullptr;
      }
    }
    return lan;
  }

  ~NetnsLan() {
    for (const auto& ns : names_) {
      KillInside(ns);
      RunToCompletion({ip_, "netns", "del", ns});
    }
  }
  NetnsLan(const NetnsLan&) = delete;
  NetnsLan& operator=(const NetnsLan&) = delete;

  const std::string& name(int host) const { return hosts_.at(host); }
  std::string address(int host) const { return "198.18.0." + std::to_string(host + 1); }
  // Every host's address but host's own, comma-separated: a --peers value.
  std::string peers_of(int host) const {
    std::string out;
    for (int i = 0; i < static_cast<int>(hosts_.size()); ++i) {
      if (i != host) out += (out.empty() ? "" : ",") + address(i);
    }
    return out;
  }

  // argv to run on host with the given environment ("NAME=value"): ip netns exec execs in place
  // (no fork), and so does env, so a pid Spawn returns for it is the program's own.
  std::vector<std::string> Command(int host, const std::vector<std::string>& env,
                                   const std::vector<std::string>& argv) const {
    std::vector<std::string> out = {ip_, "netns", "exec", name(host), "env"};
    out.insert(out.end(), env.begin(), env.end());
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }

  // Shapes host's link to rate (tc's notation, e.g. "1gbit") both ways, as an Ethernet link of that
  // speed would: a tbf qdisc on its eth0 (what it sends) and on its switch port (what it receives).
  // tbf, not netem: netem is not built into every kernel these tests run on. The bucket is 256 KB
  // (2 ms at 1 Gbit/s): much smaller, and the timer's granularity holds a fast sender below the
  // rate; the queue holds 20 ms before tbf drops. False and *why on failure.
  bool ShapeLink(int host, const std::string& rate, std::string* why) const {
    const std::string tc = FindTool("tc");
    if (tc.empty()) {
      *why = "needs iproute2's tc in PATH";
      return false;
    }
    const std::string port = "port" + std::to_string(host);
    for (const auto& [ns, dev] : {std::pair{name(host), std::string("eth0")}, std::pair{names_.front(), port}}) {
      std::string out;
      if (RunToCompletion({tc, "-n", ns, "qdisc", "replace", "dev", dev, "root", "tbf", "rate", rate, "burst", "256kb",
                   "latency", "20ms"},
                  &out) != 0) {
        *why = "tc -n " + ns + " qdisc replace dev " + dev + " root tbf rate " + rate + ": " + out;
        return false;
      }
    }
    return true;
  }

  // Takes host's link down or up, as a cable pulled out and plugged back in would.
  bool SetLink(int host, bool up) const {
    return RunToCompletion({ip_, "-n", name(host), "link", "set", "eth0", up ? "up" : "down"}) == 0;
  }

 private:
  explicit NetnsLan(std::string ip) : ip_(std::move(ip)) {}

  void KillInside(const std::string& ns) const {
    std::string out;
    if (RunToCompletion({ip_, "netns", "pids", ns}, &out) != 0) return;
    std::istringstream in(out);
    for (long pid; in >> pid;) {
      kill(static_cast<pid_t>(pid), SIGKILL);
      waitpid(static_cast<pid_t>(pid), nullptr, 0);  // reaps our own children; others fail at once
    }
  }

  // Namespaces named "qsnt<pid>-..." whose test process is gone (killed before its destructor ran).
  static void RemoveStale(const std::string& ip) {
    std::string out;
    if (RunToCompletion({ip, "netns", "list"}, &out) != 0) return;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (name.rfind("qsnt", 0) != 0) continue;
      const long pid = std::atol(name.c_str() + 4);
      if (pid <= 0 || kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
      RunToCompletion({ip, "netns", "del", name});
    }
  }

  std::string ip_;
  std::vector<std::string> names_;  // every namespace made, the switch first
  std::vector<std::string> hosts_;
};

// The name prefix of this process's LANs: RemoveStale recognises it. tag tells tests apart.
inline std::string NetnsPrefix(const std::string& tag) { return "qsnt" + std::to_string(getpid()) + "-" + tag; }

}  // namespace qs
