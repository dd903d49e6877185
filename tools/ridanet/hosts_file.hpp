// A string across hosts (deploy/hosts/*.toml): which hosts there are, where each one's
// processes start, the network profile each uses, and which stations it carries. Stations go to
// hosts in string order (a host carries a contiguous run of the string, as drill pipe does);
// the BHA's services (motor, capsule) go with station 0, the navigator with the surface.
//
//   name = "three-hosts"
//   launcher = "h2"                          # the host `ridanet up` runs on (its participant)
//   [[host]]
//   name = "h0"
//   start = "netns"                          # netns | here | external (see below)
//   netns = "ridanet-h0"                     # start = "netns": `ip netns exec` this namespace
//   profile = "../profiles/three-hosts-h0.toml"   # relative to this file
//   stations = 2                             # optional: how many (default: an even share)
//   exec_prefix = ["nice", "-n", "5"]        # optional: put before each of its commands
//
// start = "netns": the launcher starts the host's processes in that network namespace (one
// machine, several "hosts": the tests); "here": in the launcher's own; "external": the
// launcher starts nothing there and writes the host's command lines to the run folder
// (host-NAME.sh) for whatever starts processes on that machine (ssh, systemd, a container
// runtime), then waits for its stations like any others.
#pragma once

#include <string>
#include <vector>

namespace ridanet::cli {

enum class HostStart { netns, here, external };

struct HostEntry {
  std::string name;
  HostStart start = HostStart::here;
  std::string netns;
  std::string profile;  // absolute or relative to the working directory once loaded
  int stations = 0;     // 0: an even share of what the others leave
  // Put before every command started there (nice, taskset, a time namespace in the tests);
  // with start = "netns" a name is looked up in PATH, otherwise give a path.
  std::vector<std::string> exec_prefix;
};

struct HostsFile {
  std::string path;
  std::string name;
  std::string launcher;  // a host name
  std::vector<HostEntry> hosts;
  const HostEntry& launcher_host() const;
};

// Throws std::runtime_error naming file:line and the key when the file is wrong.
HostsFile load_hosts_file(const std::string& path);

// The first and last station index of each host (same order as hosts), for a string of n
// stations; throws when the counts do not add up or a host would carry none.
struct StationBlock {
  int first = 0;
  int last = -1;
};
std::vector<StationBlock> place_stations(const HostsFile& f, int n);

}  // namespace ridanet::cli
