// wire_tap: the tests' view of the wire between "hosts" (tests/support/hosts_sandbox.sh).
//   wire_tap count --subnet 10.77.0.0/24 --out FILE
//       counts every frame on every interface of its namespace but the bridge device (each
//       port once per direction) until SIGTERM: IPv4 inside the subnet, IPv4 with a source or
//       destination outside it, IPv6, ARP, anything else; writes JSON.
//   wire_tap bump --a IF --b IF --udp-port P --flip-at K --min-payload N --marker HEX
//                 --out FILE [--dump FILE]
//       a bump in the wire: forwards every frame between interfaces a and b (the two hosts'
//       ports, not bridged), and in every UDP datagram to port P with at least N payload
//       octets inverts octet K of the payload (a tampering middlebox); counts datagrams
//       forwarded, tampered, and those whose payload contains MARKER (plaintext on the wire).
// Raw AF_PACKET sockets, so it needs CAP_NET_RAW (the sandbox runs as root).
#include <arpa/inet.h>
#include <linux/if_packet.h>
#include <net/ethernet.h>
#include <net/if.h>
#include <netinet/ip.h>
#include <netinet/udp.h>
#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace {

int open_socket(int ifindex) {
  const int fd = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
  if (fd < 0) {
    std::perror("wire_tap: socket(AF_PACKET)");
    std::exit(2);
  }
  const int big = 8 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &big, sizeof big);
  sockaddr_ll sll{};
  sll.sll_family = AF_PACKET;
  sll.sll_protocol = htons(ETH_P_ALL);
  sll.sll_ifindex = ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&sll), sizeof sll) != 0) {
    std::perror("wire_tap: bind");
    std::exit(2);
  }
  return fd;
}

int index_of(const std::string& name) {
  const unsigned i = if_nametoindex(name.c_str());
  if (i == 0) {
    std::fprintf(stderr, "wire_tap: no interface %s\n", name.c_str());
    std::exit(2);
  }
  return static_cast<int>(i);
}

int stop_fd() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  sigprocmask(SIG_BLOCK, &set, nullptr);
  return signalfd(-1, &set, 0);
}

struct Ipv4 {
  const iphdr* ip = nullptr;
  const udphdr* udp = nullptr;         // first fragment of a UDP datagram only
  std::size_t udp_payload_offset = 0;  // in the frame
};

Ipv4 parse(const uint8_t* f, std::size_t n) {
  Ipv4 r;
  if (n < sizeof(ether_header) + sizeof(iphdr)) return r;
  r.ip = reinterpret_cast<const iphdr*>(f + sizeof(ether_header));
  const std::size_t ihl = r.ip->ihl * 4u;
  const bool first_fragment = (ntohs(r.ip->frag_off) & 0x1fff) == 0;
  if (r.ip->protocol == IPPROTO_UDP && first_fragment &&
      n >= sizeof(ether_header) + ihl + sizeof(udphdr)) {
    r.udp = reinterpret_cast<const udphdr*>(f + sizeof(ether_header) + ihl);
    r.udp_payload_offset = sizeof(ether_header) + ihl + sizeof(udphdr);
  }
  return r;
}

bool in_subnet(uint32_t addr_be, uint32_t net, uint32_t mask) {
  return (ntohl(addr_be) & mask) == net;
}

int count(const std::string& subnet, const std::string& out) {
  const auto slash = subnet.find('/');
  in_addr a{};
  if (slash == std::string::npos || inet_pton(AF_INET, subnet.substr(0, slash).c_str(), &a) != 1) {
    std::fprintf(stderr, "wire_tap: --subnet %s: expected A.B.C.D/N\n", subnet.c_str());
    return 2;
  }
  const int bits = std::stoi(subnet.substr(slash + 1));
  const uint32_t mask = bits == 0 ? 0 : ~uint32_t{0} << (32 - bits);
  const uint32_t net = ntohl(a.s_addr) & mask;
  const int sig = stop_fd();
  const int fd = open_socket(0);  // every interface of this namespace
  const unsigned bridge = if_nametoindex("br0");
  std::map<std::string, uint64_t> n;
  std::map<std::string, uint64_t> per_if;
  std::vector<std::string> outside;
  std::vector<uint8_t> buf(65536 + 64);
  for (;;) {
    pollfd p[2] = {{fd, POLLIN, 0}, {sig, POLLIN, 0}};
    if (poll(p, 2, -1) < 0) continue;
    if (p[1].revents) break;
    sockaddr_ll from{};
    socklen_t fl = sizeof from;
    const auto len =
        recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
    if (len <= 0) continue;
    if (bridge != 0 && from.sll_ifindex == static_cast<int>(bridge)) continue;  // seen on ports
    char name[IF_NAMESIZE] = "?";
    if_indextoname(static_cast<unsigned>(from.sll_ifindex), name);
    ++per_if[name];
    ++n["frames"];
    const auto proto = ntohs(from.sll_protocol);
    if (proto == ETH_P_IP) {
      const auto ip = parse(buf.data(), static_cast<std::size_t>(len));
      if (ip.ip && in_subnet(ip.ip->saddr, net, mask) && in_subnet(ip.ip->daddr, net, mask)) {
        ++n["ipv4_in_subnet"];
      } else {
        ++n["ipv4_outside"];
        if (ip.ip && outside.size() < 10) {
          char s[INET_ADDRSTRLEN], d[INET_ADDRSTRLEN];
          inet_ntop(AF_INET, &ip.ip->saddr, s, sizeof s);
          inet_ntop(AF_INET, &ip.ip->daddr, d, sizeof d);
          outside.push_back(std::string(s) + "->" + d);
        }
      }
    } else if (proto == ETH_P_IPV6) {
      ++n["ipv6"];
    } else if (proto == ETH_P_ARP) {
      ++n["arp"];
    } else {
      ++n["other"];
    }
  }
  std::ofstream o(out);
  o << "{";
  for (const char* k : {"frames", "ipv4_in_subnet", "ipv4_outside", "ipv6", "arp", "other"})
    o << "\"" << k << "\": " << n[k] << ", ";
  o << "\"interfaces\": {";
  bool first = true;
  for (const auto& [k, v] : per_if)
    o << (first ? "" : ", ") << "\"" << k << "\": " << v, first = false;
  o << "}, \"outside_examples\": [";
  for (std::size_t i = 0; i < outside.size(); ++i)
    o << (i ? ", " : "") << "\"" << outside[i] << "\"";
  o << "]}\n";
  return 0;
}

std::vector<uint8_t> hex(const std::string& s) {
  std::vector<uint8_t> v;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2)
    v.push_back(static_cast<uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
  return v;
}

int bump(const std::string& ia, const std::string& ib, int port, std::size_t flip_at,
         std::size_t min_payload, const std::string& marker_hex, const std::string& out,
         const std::string& dump) {
  const auto marker = hex(marker_hex);
  const int sig = stop_fd();
  const int ifs[2] = {index_of(ia), index_of(ib)};
  const int fds[2] = {open_socket(ifs[0]), open_socket(ifs[1])};
  uint64_t forwarded = 0, udp_to_port = 0, tampered = 0, marker_seen = 0;
  std::vector<uint8_t> buf(65536 + 64);
  for (;;) {
    pollfd p[3] = {{fds[0], POLLIN, 0}, {fds[1], POLLIN, 0}, {sig, POLLIN, 0}};
    if (poll(p, 3, -1) < 0) continue;
    if (p[2].revents) break;
    for (int side = 0; side < 2; ++side) {
      if (!(p[side].revents & POLLIN)) continue;
      sockaddr_ll from{};
      socklen_t fl = sizeof from;
      const auto len =
          recvfrom(fds[side], buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
      if (len <= 0 || from.sll_pkttype == PACKET_OUTGOING) continue;  // our own sends
      auto n = static_cast<std::size_t>(len);
      if (ntohs(from.sll_protocol) == ETH_P_IP) {
        const auto ip = parse(buf.data(), n);
        if (ip.udp) {
          auto* udp = const_cast<udphdr*>(ip.udp);
          // The sender's checksum may be only partial (offload); IPv4 allows none at all.
          udp->check = 0;
          const std::size_t payload = ntohs(udp->len) - sizeof(udphdr);
          const std::size_t here = n - ip.udp_payload_offset;  // payload octets in this frame
          if (ntohs(udp->dest) == port) {
            ++udp_to_port;
            const uint8_t* b = buf.data() + ip.udp_payload_offset;
            if (!marker.empty() &&
                std::search(b, b + here, marker.begin(), marker.end()) != b + here)
              ++marker_seen;
            if (payload >= min_payload && flip_at < here) {
              if (tampered == 0 && !dump.empty()) {  // the first one, for whoever reads the test
                std::ofstream d(dump);
                for (std::size_t i = 0; i < here; ++i)
                  d << std::hex << (i % 16 == 0 ? (i ? "\n" : "") : " ") << int(b[i]);
                d << "\ninverted octet " << std::dec << flip_at << " of " << here << "\n";
              }
              buf[ip.udp_payload_offset + flip_at] ^= 0xFF;
              ++tampered;
            }
          }
        }
      }
      sockaddr_ll to{};
      to.sll_family = AF_PACKET;
      to.sll_ifindex = ifs[1 - side];
      to.sll_halen = ETH_ALEN;
      std::memcpy(to.sll_addr, buf.data(), ETH_ALEN);
      if (sendto(fds[1 - side], buf.data(), n, 0, reinterpret_cast<sockaddr*>(&to), sizeof to) ==
          static_cast<ssize_t>(n))
        ++forwarded;
    }
  }
  std::ofstream(out) << "{\"forwarded\": " << forwarded << ", \"udp_to_port\": " << udp_to_port
                     << ", \"tampered\": " << tampered << ", \"marker_seen\": " << marker_seen
                     << "}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wire_tap: count or tamper with the frames between test hosts"};
  app.require_subcommand(1);
  std::string subnet = "10.77.0.0/24", out, ia, ib, marker, dump;
  int port = 0;
  std::size_t flip_at = 0, min_payload = 0;
  auto* c = app.add_subcommand("count", "count frames by kind until SIGTERM");
  c->add_option("--subnet", subnet)->capture_default_str();
  c->add_option("--out", out)->required();
  auto* b = app.add_subcommand("bump", "forward between two interfaces, tampering with UDP");
  b->add_option("--a", ia)->required();
  b->add_option("--b", ib)->required();
  b->add_option("--udp-port", port)->required();
  b->add_option("--flip-at", flip_at, "octet of the UDP payload to invert")->required();
  b->add_option("--dump", dump, "write the first tampered datagram here (hex)");
  b->add_option("--min-payload", min_payload)->capture_default_str();
  b->add_option("--marker", marker, "hex octets to look for in the UDP payload");
  b->add_option("--out", out)->required();
  CLI11_PARSE(app, argc, argv);
  if (c->parsed()) return count(subnet, out);
  return bump(ia, ib, port, flip_at, min_payload, marker, out, dump);
}
