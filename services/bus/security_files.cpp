#include "services/bus/security_files.hpp"

#include <unistd.h>

#include <fmt/format.h>

namespace ridanet::bus {

SecurityFiles SecurityFiles::from_dir(const std::string& dir, const std::string& name) {
  SecurityFiles f;
  f.identity_ca = dir + "/ca.pem";
  f.permissions_ca = dir + "/ca.pem";
  f.identity_certificate = fmt::format("{}/{}.cert.pem", dir, name);
  f.private_key = fmt::format("{}/{}.key.pem", dir, name);
  f.governance = dir + "/governance.p7s";
  f.permissions = dir + "/permissions.p7s";
  return f;
}

std::string SecurityFiles::validate() const {
  if (!enabled()) return {};
  const std::pair<const char*, const std::string*> files[] = {
      {"identity_ca", &identity_ca}, {"identity_certificate", &identity_certificate},
      {"private_key", &private_key}, {"permissions_ca", &permissions_ca},
      {"governance", &governance},   {"permissions", &permissions}};
  for (const auto& [field, path] : files) {
    if (path->empty())
      return fmt::format("security file {} is not set (all six are needed)", field);
    if (access(path->c_str(), R_OK) != 0)
      return fmt::format(
          "security file {} = '{}' cannot be read; generate the run's material with `ridanet up "
          "--secure` (it writes it under the run folder's security/)",
          field, *path);
  }
  return {};
}

std::string security_unsupported_reason(bool cyclone) {
  if (!cyclone) return {};
  return "Cyclone DDS 0.10.2 as built by Debian 12 ships the DDS Security headers but no "
         "security plugin libraries (no dds_security_auth/ac/crypto), so a Cyclone participant "
         "cannot authenticate or encrypt: a secured string runs on fastdds only";
}

}  // namespace ridanet::bus
