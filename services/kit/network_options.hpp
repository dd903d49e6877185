// The command-line options every ridanet participant process shares for where its DDS traffic
// goes: a network profile (deploy/profiles/*.toml; default loopback) and, for a secured
// string, the run's security folder and this process's identity in it.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "services/bus/network_profile.hpp"

namespace ridanet::kit {

struct NetworkOptions {
  std::string profile_path;  // empty: loopback
  std::string security_dir;  // empty: not secured
  std::string identity;      // NAME of NAME.cert.pem / NAME.key.pem in security_dir
};

void add_network_options(CLI::App& app, NetworkOptions& o);

// The profile these options name, with its security files; throws std::runtime_error naming
// the option and what is wrong.
bus::NetworkProfile load_network_profile(const NetworkOptions& o);

}  // namespace ridanet::kit
