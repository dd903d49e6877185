// What this process has actually bound, read from the kernel (/proc), not from any vendor's
// idea of it: the doctor's evidence that DDS stays on loopback.
#pragma once

#include <string>
#include <vector>

namespace ridanet::bus {

struct BoundSocket {
  std::string protocol;  // "udp" or "udp6" or "tcp"/"tcp6"
  std::string address;   // local address, dotted quad or IPv6 text
  int port = 0;
  bool loopback = false;  // 127.0.0.0/8 or ::1
  bool wildcard = false;  // 0.0.0.0 or :: (all interfaces)
  std::string device;     // SO_BINDTODEVICE, when the socket is tied to one interface
  int fd = -1;            // this process' descriptor for it
  // Traffic can only come from loopback: a loopback address, or any address on device lo.
  bool loopback_only() const { return loopback || device == "lo"; }
};

// Every UDP/TCP socket owned by this process (matched by inode through /proc/self/fd).
std::vector<BoundSocket> sockets_of_this_process();

// The descriptors of this process that are sockets (/proc/self/fd only, ascending): cheap, unlike
// sockets_of_this_process(), whose /proc/net/tcp read walks the kernel's whole TCP hash table
// (measured: 3 % of a 400-station start-up's samples in established_get_first).
std::vector<int> socket_fds_of_this_process();

// The name of the interface that holds this IPv4 address ("lo" for 127.0.0.1); empty if none.
std::string interface_name_for(const std::string& ipv4);

// Ties every wildcard-bound UDP socket of this process not in `known_fds` to `device`
// (SO_BINDTODEVICE), so it receives only what arrives on that interface. Cyclone DDS 0.10 always
// binds its receive sockets to INADDR_ANY (ddsi_udp.c: bind_to_any for RECV_UC) and has no option
// against it. Returns how many sockets it tied; throws std::runtime_error naming the socket and
// errno when the kernel refuses (e.g. without CAP_NET_RAW).
int tie_new_wildcard_sockets(const std::vector<int>& known_fds, const std::string& device);

}  // namespace ridanet::bus
