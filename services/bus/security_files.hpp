// DDS Security (OMG DDS Security 1.1) material of one participant: the built-in plugins'
// files — PKI-DH authentication (identity CA, identity certificate, private key), access
// control (permissions CA, signed governance and permissions documents), and AES-GCM-GMAC
// cryptography, which needs no file. No vendor headers: the launcher writes these files
// (tools/ridanet/security_material.hpp) and the bus hands them to the vendor.
#pragma once

#include <string>

namespace ridanet::bus {

struct SecurityFiles {
  std::string identity_ca;           // PEM: the CA every identity certificate is checked against
  std::string identity_certificate;  // PEM: this participant's certificate (its subject name)
  std::string private_key;           // PEM: its private key
  std::string permissions_ca;        // PEM: the CA that signed governance and permissions
  std::string governance;            // S/MIME-signed governance document
  std::string permissions;           // S/MIME-signed permissions document (grants by subject)

  // Off unless an identity certificate is given.
  bool enabled() const { return !identity_certificate.empty(); }
  // The files a run's security folder holds for identity `name`: ca.pem, governance.p7s,
  // permissions.p7s, NAME.cert.pem, NAME.key.pem (tools/ridanet/security_material.hpp).
  static SecurityFiles from_dir(const std::string& dir, const std::string& name);
  // Empty when every file is readable, else which one is not and what to do.
  std::string validate() const;
};

// Why a vendor cannot run secured here (empty when it can): Debian 12's Cyclone DDS 0.10.2 has
// the security headers but no plugin libraries (../shared/DDS-NOTES.md, "Security").
std::string security_unsupported_reason(bool cyclone);

}  // namespace ridanet::bus
