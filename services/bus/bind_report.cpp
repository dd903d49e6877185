#include "services/bus/bind_report.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <map>
#include <stdexcept>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace ridanet::bus {
namespace {

std::map<unsigned long, int> socket_inodes() {
  std::map<unsigned long, int> out;
  DIR* d = opendir("/proc/self/fd");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    const std::string path = std::string("/proc/self/fd/") + e->d_name;
    char buf[128];
    const ssize_t n = readlink(path.c_str(), buf, sizeof buf - 1);
    if (n <= 0) continue;
    buf[n] = 0;
    unsigned long inode = 0;
    if (std::sscanf(buf, "socket:[%lu]", &inode) == 1) out.emplace(inode, std::atoi(e->d_name));
  }
  closedir(d);
  return out;
}

// /proc/net/{udp,tcp}[6] rows: "sl local_address rem_address st ... inode".
void read_table(const std::string& proto, const std::map<unsigned long, int>& inodes,
                std::vector<BoundSocket>& out) {
  std::ifstream f("/proc/self/net/" + proto);
  std::string line;
  std::getline(f, line);  // header
  const bool v6 = proto.back() == '6';
  while (std::getline(f, line)) {
    std::istringstream is(line);
    std::string sl, local, remote, st, queues, timer, retr, uid, timeout;
    unsigned long inode = 0;
    is >> sl >> local >> remote >> st >> queues >> timer >> retr >> uid >> timeout >> inode;
    if (!inodes.count(inode)) continue;
    if (proto.rfind("tcp", 0) == 0 && st != "0A") continue;  // listening TCP sockets only
    const auto colon = local.find(':');
    BoundSocket b;
    b.protocol = proto;
    b.port = static_cast<int>(std::stoul(local.substr(colon + 1), nullptr, 16));
    const std::string hex = local.substr(0, colon);
    char text[INET6_ADDRSTRLEN] = {};
    if (!v6) {
      in_addr a{};
      a.s_addr = static_cast<in_addr_t>(std::stoul(hex, nullptr, 16));  // kernel byte order
      inet_ntop(AF_INET, &a, text, sizeof text);
      b.loopback = (ntohl(a.s_addr) >> 24) == 127;
      b.wildcard = a.s_addr == 0;
    } else {
      in6_addr a{};
      for (std::size_t i = 0; i < 4; ++i) {
        const auto word = static_cast<uint32_t>(std::stoul(hex.substr(8 * i, 8), nullptr, 16));
        std::memcpy(&a.s6_addr[4 * i], &word, 4);
      }
      inet_ntop(AF_INET6, &a, text, sizeof text);
      b.loopback = IN6_IS_ADDR_LOOPBACK(&a);
      b.wildcard = IN6_IS_ADDR_UNSPECIFIED(&a);
    }
    b.address = text;
    b.fd = inodes.at(inode);
    char dev[IFNAMSIZ + 1] = {};
    socklen_t len = IFNAMSIZ;
    if (getsockopt(b.fd, SOL_SOCKET, SO_BINDTODEVICE, dev, &len) == 0) b.device = dev;
    out.push_back(b);
  }
}

}  // namespace

std::vector<BoundSocket> sockets_of_this_process() {
  const auto inodes = socket_inodes();
  std::vector<BoundSocket> out;
  for (const char* proto : {"udp", "udp6", "tcp", "tcp6"}) read_table(proto, inodes, out);
  return out;
}

std::vector<int> socket_fds_of_this_process() {
  std::vector<int> out;
  for (const auto& [inode, fd] : socket_inodes()) out.push_back(fd);
  std::sort(out.begin(), out.end());
  return out;
}

std::string interface_name_for(const std::string& ipv4) {
  in_addr want{};
  if (inet_pton(AF_INET, ipv4.c_str(), &want) != 1) return {};
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return {};
  std::string name;
  for (ifaddrs* i = list; i; i = i->ifa_next)
    if (i->ifa_addr && i->ifa_addr->sa_family == AF_INET &&
        reinterpret_cast<sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr == want.s_addr) {
      name = i->ifa_name;
      break;
    }
  freeifaddrs(list);
  return name;
}

int tie_new_wildcard_sockets(const std::vector<int>& known_fds, const std::string& device) {
  int tied = 0;
  for (const auto& s : sockets_of_this_process()) {
    if (!s.wildcard || s.protocol.rfind("udp", 0) != 0 || !s.device.empty()) continue;
    if (std::find(known_fds.begin(), known_fds.end(), s.fd) != known_fds.end()) continue;
    if (setsockopt(s.fd, SOL_SOCKET, SO_BINDTODEVICE, device.c_str(),
                   static_cast<socklen_t>(device.size())) != 0)
      throw std::runtime_error("cannot tie socket " + s.address + ":" + std::to_string(s.port) +
                               " to interface " + device + ": " + std::strerror(errno) +
                               " (needs CAP_NET_RAW; run as root or in a user+network namespace)");
    ++tied;
  }
  return tied;
}

}  // namespace ridanet::bus
