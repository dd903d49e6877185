#include "services/kit/network_options.hpp"

#include <stdexcept>

namespace ridanet::kit {

void add_network_options(CLI::App& app, NetworkOptions& o) {
  app.add_option("--profile", o.profile_path,
                 "Network profile TOML (deploy/profiles/*.toml): interface and peers; default "
                 "loopback only");
  app.add_option("--security-dir", o.security_dir,
                 "DDS Security material of the run (`ridanet up --secure` writes it): secured "
                 "participant, Fast DDS only");
  app.add_option("--identity", o.identity,
                 "With --security-dir: this process's identity (NAME.cert.pem, NAME.key.pem)");
}

bus::NetworkProfile load_network_profile(const NetworkOptions& o) {
  auto p = o.profile_path.empty() ? bus::NetworkProfile::loopback()
                                  : bus::NetworkProfile::from_file(o.profile_path);
  if (o.security_dir.empty() != o.identity.empty())
    throw std::runtime_error(
        "--security-dir and --identity go together: give both for a secured participant, or "
        "neither");
  if (!o.security_dir.empty()) {
    p.security = bus::SecurityFiles::from_dir(o.security_dir, o.identity);
    if (auto err = p.security.validate(); !err.empty())
      throw std::runtime_error("--security-dir " + o.security_dir + ": " + err);
  }
  return p;
}

}  // namespace ridanet::kit
