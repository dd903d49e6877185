// What a child process has cost so far, read from /proc (Linux): CPU time (user + system) and
// resident memory. For the run summary's per-process figures.
#pragma once

#include <sys/types.h>

#include <optional>

namespace ridanet::cli {

struct ProcessUsage {
  double cpu_s = 0.0;   // utime + stime
  double rss_mb = 0.0;  // VmRSS
};

// nullopt when the process is gone or /proc cannot be read.
std::optional<ProcessUsage> process_usage(pid_t pid);

}  // namespace ridanet::cli
