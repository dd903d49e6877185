#include "services/bus/security_material.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ridanet::bus {
namespace {

namespace fs = std::filesystem;

// Runs `openssl ARGS...` (no shell), its output appended to LOG; throws with the log's tail.
void openssl(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  std::string prog = "openssl";
  argv.push_back(prog.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("security material: fork failed for openssl");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    execvp("openssl", argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    auto text = ss.str();
    if (text.size() > 600) text = text.substr(text.size() - 600);
    std::string cmd = "openssl";
    for (const auto& a : args) cmd += " " + a;
    throw std::runtime_error(fmt::format(
        "security material: `{}` failed (exit {}){}; is Debian's openssl package installed?\n{}",
        cmd, WIFEXITED(status) ? WEXITSTATUS(status) : -1,
        WIFEXITED(status) && WEXITSTATUS(status) == 127 ? " (openssl not found)" : "", text));
  }
}

std::string utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string domains_xml(const SecurityMaterialOptions& o) {
  return fmt::format("<domains><id_range><min>{}</min><max>{}</max></id_range></domains>",
                     o.domain_min, o.domain_max);
}

// Every message of the domain encrypted and authenticated as a whole (rtps_protection_kind
// ENCRYPT: AES-GCM over the RTPS message, so headers, heartbeats and data alike), discovery and
// liveliness too; only authenticated participants join, and every reader and writer is
// checked against the permissions.
std::string governance_xml(const SecurityMaterialOptions& o) {
  return fmt::format(
      R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <domain_access_rules>
    <domain_rule>
      {}
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>NONE</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)",
      domains_xml(o));
}

std::string topics_xml(const std::vector<std::string>& patterns) {
  std::string s = "<topics>";
  for (const auto& p : patterns) s += "<topic>" + p + "</topic>";
  return s + "</topics><partitions><partition>*</partition></partitions>";
}

std::string permissions_xml(const SecurityMaterialOptions& o) {
  const std::time_t now = std::time(nullptr);
  std::string grants;
  for (const auto& g : o.grants) {
    std::string rule;
    if (!g.publish.empty()) rule += "<publish>" + topics_xml(g.publish) + "</publish>";
    if (!g.subscribe.empty()) rule += "<subscribe>" + topics_xml(g.subscribe) + "</subscribe>";
    grants += fmt::format(
        R"(
    <grant name="{0}">
      <subject_name>{1}</subject_name>
      <validity><not_before>{2}</not_before><not_after>{3}</not_after></validity>
      <allow_rule>{4}{5}</allow_rule>
      <default>DENY</default>
    </grant>)",
        g.name, security_subject(g.name), utc(now - 86400), utc(now + 86400L * o.validity_days),
        domains_xml(o), rule);
  }
  return fmt::format(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <permissions>{}
  </permissions>
</dds>
)",
                     grants);
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("security material: cannot write " + p.string());
}

bool valid_name(const std::string& n) {
  if (n.empty()) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      return false;
  return true;
}

}  // namespace

std::vector<std::string> ridanet_topic_patterns() {
  return {"air", "bha/*", "surface/*", "sim/*"};
}

std::string security_subject(const std::string& name) {
  return "CN=" + name + ",O=ridanet";
}

void generate_security_material(const SecurityMaterialOptions& o) {
  if (o.grants.empty()) throw std::invalid_argument("security material: no identities to make");
  for (const auto& g : o.grants)
    if (!valid_name(g.name))
      throw std::invalid_argument(fmt::format(
          "security material: identity name '{}' must be letters, digits, '-', '_' or '.'",
          g.name));
  const fs::path dir(o.dir);
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_all, fs::perm_options::replace);
  const mode_t old_mask = umask(077);  // keys and everything else 0600
  struct Restore {
    mode_t m;
    ~Restore() { umask(m); }
  } restore{old_mask};
  const std::string log = (dir / "openssl.log").string();
  const std::string days = std::to_string(o.validity_days);
  const std::string ca = (dir / "ca.pem").string(), ca_key = (dir / "ca.key.pem").string();
  const std::vector<std::string> ec = {"-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1",
                                       "-nodes"};
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  openssl(with(with({"req", "-x509"}, ec), {"-keyout", ca_key, "-out", ca, "-days", days, "-sha256",
                                            "-subj", "/O=ridanet/CN=" + o.ca_name}),
          log);
  int serial = 1;
  for (const auto& g : o.grants) {
    const std::string key = (dir / (g.name + ".key.pem")).string();
    const std::string csr = (dir / (g.name + ".csr")).string();
    const std::string cert = (dir / (g.name + ".cert.pem")).string();
    openssl(with(with({"req", "-new"}, ec),
                 {"-keyout", key, "-out", csr, "-subj", "/O=ridanet/CN=" + g.name}),
            log);
    openssl({"x509", "-req", "-in", csr, "-CA", ca, "-CAkey", ca_key, "-set_serial",
             std::to_string(++serial), "-days", days, "-sha256", "-out", cert},
            log);
    fs::remove(csr);
  }
  write_file(dir / "governance.xml", governance_xml(o));
  write_file(dir / "permissions.xml", permissions_xml(o));
  for (const char* doc : {"governance", "permissions"})
    openssl({"smime", "-sign", "-text", "-in", (dir / (std::string(doc) + ".xml")).string(), "-out",
             (dir / (std::string(doc) + ".p7s")).string(), "-signer", ca, "-inkey", ca_key},
            log);
  fs::remove(ca_key);
}

}  // namespace ridanet::bus
