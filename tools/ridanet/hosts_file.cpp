#include "tools/ridanet/hosts_file.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace ridanet::cli {
namespace {

namespace fs = std::filesystem;

std::string at(const std::string& path, const toml::node& n) {
  return fmt::format("{}:{}", path, n.source().begin.line);
}

std::string string_of(const std::string& path, const std::string& key, const toml::node& n) {
  if (!n.is_string())
    throw std::runtime_error(fmt::format("{}: key '{}': expected a string", at(path, n), key));
  return *n.value<std::string>();
}

HostEntry load_host(const std::string& path, const toml::table& t, const toml::node& where) {
  HostEntry h;
  bool has_start = false;
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (k == "name") {
      h.name = string_of(path, k, node);
    } else if (k == "start") {
      const auto v = string_of(path, k, node);
      has_start = true;
      if (v == "netns")
        h.start = HostStart::netns;
      else if (v == "here")
        h.start = HostStart::here;
      else if (v == "external")
        h.start = HostStart::external;
      else
        throw std::runtime_error(
            fmt::format("{}: key 'start': '{}' is not netns, here or external", at(path, node), v));
    } else if (k == "netns") {
      h.netns = string_of(path, k, node);
    } else if (k == "profile") {
      const fs::path p(string_of(path, k, node));
      h.profile = fs::absolute(p.is_absolute() ? p : fs::path(path).parent_path() / p)
                      .lexically_normal()
                      .string();
    } else if (k == "stations") {
      if (!node.is_integer() || *node.value<int64_t>() < 1)
        throw std::runtime_error(
            fmt::format("{}: key 'stations': expected a whole number >= 1", at(path, node)));
      h.stations = static_cast<int>(*node.value<int64_t>());
    } else if (k == "exec_prefix") {
      const auto* arr = node.as_array();
      if (!arr || arr->empty())
        throw std::runtime_error(fmt::format(
            "{}: key 'exec_prefix': expected a non-empty array of strings", at(path, node)));
      for (auto&& e : *arr) h.exec_prefix.push_back(string_of(path, k, e));
    } else {
      throw std::runtime_error(fmt::format(
          "{}: [[host]] key '{}': unknown (known: name, start, netns, profile, stations, "
          "exec_prefix)",
          at(path, node), k));
    }
  }
  if (h.name.empty())
    throw std::runtime_error(fmt::format("{}: [[host]] needs a name", at(path, where)));
  if (h.profile.empty())
    throw std::runtime_error(fmt::format("{}: host '{}' needs a profile (deploy/profiles/*.toml)",
                                         at(path, where), h.name));
  if (!has_start && !h.netns.empty()) h.start = HostStart::netns;
  if (h.start == HostStart::netns && h.netns.empty())
    throw std::runtime_error(fmt::format("{}: host '{}': start = \"netns\" needs netns = \"NAME\"",
                                         at(path, where), h.name));
  return h;
}

}  // namespace

const HostEntry& HostsFile::launcher_host() const {
  for (const auto& h : hosts)
    if (h.name == launcher) return h;
  throw std::logic_error("hosts file without its launcher host");
}

HostsFile load_hosts_file(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(
        fmt::format("{}:{}: {} (hosts file)", path, e.source().begin.line, e.description()));
  }
  HostsFile f;
  f.path = path;
  f.name = path;
  for (auto&& [key, node] : t) {
    const std::string k(key.str());
    if (k == "name") {
      f.name = string_of(path, k, node);
    } else if (k == "launcher") {
      f.launcher = string_of(path, k, node);
    } else if (k == "host") {
      const auto* arr = node.as_array();
      if (!arr)
        throw std::runtime_error(fmt::format("{}: 'host' must be [[host]] tables", at(path, node)));
      for (auto&& e : *arr) {
        const auto* ht = e.as_table();
        if (!ht)
          throw std::runtime_error(fmt::format("{}: 'host' must be [[host]] tables", at(path, e)));
        f.hosts.push_back(load_host(path, *ht, e));
      }
    } else {
      throw std::runtime_error(fmt::format(
          "{}: key '{}': unknown (known: name, launcher, [[host]])", at(path, node), k));
    }
  }
  if (f.hosts.empty()) throw std::runtime_error(path + ": no [[host]] entries");
  std::set<std::string> names;
  for (const auto& h : f.hosts)
    if (!names.insert(h.name).second)
      throw std::runtime_error(fmt::format("{}: host name '{}' appears twice", path, h.name));
  if (f.launcher.empty()) f.launcher = f.hosts.back().name;
  if (!names.count(f.launcher))
    throw std::runtime_error(
        fmt::format("{}: launcher = \"{}\" is not one of the hosts", path, f.launcher));
  if (f.launcher_host().start == HostStart::external)
    throw std::runtime_error(
        fmt::format("{}: the launcher's host '{}' cannot be external: the launcher runs there",
                    path, f.launcher));
  return f;
}

std::vector<StationBlock> place_stations(const HostsFile& f, int n) {
  int fixed = 0, shares = 0;
  for (const auto& h : f.hosts) {
    fixed += h.stations;
    if (h.stations == 0) ++shares;
  }
  if (fixed > n || (shares == 0 && fixed != n))
    throw std::runtime_error(
        fmt::format("{}: the hosts' station counts add up to {}, the string has {} stations",
                    f.path, fixed, n));
  const int rest = n - fixed;
  if (shares > rest)
    throw std::runtime_error(fmt::format(
        "{}: {} stations left for {} hosts without a count: each host needs one at least", f.path,
        rest, shares));
  std::vector<StationBlock> out;
  int next = 0, share_index = 0;
  for (const auto& h : f.hosts) {
    int count = h.stations;
    if (count == 0) {
      // Even shares; the first hosts take one more when it does not divide.
      count = rest / shares + (share_index < rest % shares ? 1 : 0);
      ++share_index;
    }
    out.push_back({next, next + count - 1});
    next += count;
  }
  return out;
}

}  // namespace ridanet::cli
