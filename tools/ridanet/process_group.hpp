// The processes of one run, started and stopped by the launcher, by PID. Children die with the
// launcher even when it is killed -9 (PR_SET_PDEATHSIG), so a run never leaves orphans.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace ridanet::cli {

struct ChildSpec {
  std::string name;               // e.g. "relay-3"
  std::vector<std::string> argv;  // argv[0] is a path
  std::string log_path;           // stdout+stderr go here
  std::string host;               // --hosts: the host it runs on (empty: here)
  bool external = false;          // started by something else on its host, not by us
};

struct ChildState {
  ChildSpec spec;
  pid_t pid = -1;
  int pidfd = -1;
  bool exited = false;
  int status = 0;  // waitpid status once exited
};

class ProcessGroup {
 public:
  ProcessGroup() = default;
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
  ~ProcessGroup();  // stop_all()

  // Starts one child; throws std::runtime_error naming it when it cannot start.
  void start(const ChildSpec& spec);
  // Waits up to timeout for any child to exit; returns its index or -1.
  int wait_any(std::chrono::milliseconds timeout);
  // SIGTERM to every running child, then SIGKILL to those still running after grace.
  void stop_all(std::chrono::milliseconds grace = std::chrono::seconds(5));
  // SIGKILL one child (fault injection) and reap it.
  void kill_one(std::size_t index);
  // Starts a stopped child again with the same spec (log appended).
  void restart(std::size_t index);

  const std::vector<ChildState>& children() const { return children_; }
  std::size_t running() const;

 private:
  void spawn(ChildState& c, bool append);
  void reap(ChildState& c);
  std::vector<ChildState> children_;
};

}  // namespace ridanet::cli
