// A run's DDS Security material, generated fresh for every run with the openssl command-line
// tool (OpenSSL 3, Debian's `openssl` package) and never kept beyond the run folder: a
// throw-away CA (ECDSA P-256), one identity certificate and key per participant name, and the
// governance and permissions documents signed by that CA (S/MIME), as the built-in plugins of
// OMG DDS Security 1.1 want them. The CA's private key is deleted once everything is signed, so
// nothing can be added to a run's trust afterwards. No vendor headers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ridanet::bus {

// What one identity may do (topic access control): topics it may publish and subscribe, as
// DDS Security fnmatch patterns; every partition. Anything else is denied.
struct SecurityGrant {
  std::string name;  // the certificate's CN and the file stem (NAME.cert.pem, NAME.key.pem)
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

struct SecurityMaterialOptions {
  std::string dir;  // created (mode 0700); files inside are 0600
  std::vector<SecurityGrant> grants;
  int32_t domain_min = 0;
  int32_t domain_max = 28;  // the bus's port mapping allows 0..28 (network_profile.hpp)
  int validity_days = 2;    // certificates and grants: a run, not a deployment
  std::string ca_name = "ridanet run CA";
};

// The topics every ridanet process of a string uses (services/topics.hpp): the radio's air,
// the BHA's and the surface's topics and the run's instrumentation.
std::vector<std::string> ridanet_topic_patterns();

// The subject name DDS Security compares with a grant (RFC 2253 order, as the plugins print
// it): "CN=NAME,O=ridanet".
std::string security_subject(const std::string& name);

// Writes ca.pem, governance.p7s, permissions.p7s and NAME.cert.pem / NAME.key.pem for every
// grant into options.dir (bus::SecurityFiles::from_dir reads them). Throws std::runtime_error
// with openssl's own message when a step fails (openssl.log in the folder keeps all of them).
void generate_security_material(const SecurityMaterialOptions& options);

}  // namespace ridanet::bus
