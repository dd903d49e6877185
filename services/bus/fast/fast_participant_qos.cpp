#include "services/bus/fast/fast_participant_qos.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "services/bus/fast/fast_security.hpp"

namespace ridanet::bus::fast {
namespace {

using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

// Participant lease announced this many times per lease, so one or two lost SPDP messages do
// not expire a live participant (Fast's own default: 20 s lease, 3 s period, about 1/7).
constexpr double kAnnouncementsPerLease = 4.0;

// SO_RCVBUF of every socket. Left at 0 Fast takes the kernel's default (net.core.rmem_default,
// 212 992 octets on Debian 12), and a participant's burst at start-up or a receive thread
// that is not scheduled for a few milliseconds overflows it: the main job lost 134 datagrams
// in its first second, a 100-station string thousands a second, each one a reliable
// sample held up until the next heartbeat. Cyclone DDS 0.10 asks for 1 MiB by default
// (Internal/SocketReceiveBufferSize); the kernel caps the request at net.core.rmem_max.
constexpr uint32_t kSocketReceiveBufferBytes = 1U << 20;

// Port 0: Fast derives the port from the RTPS port mapping in wire_protocol().port.
Locator_t udpv4(const std::string& address, int32_t port = 0) {
  Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(l, address);
  l.port = static_cast<uint32_t>(port);
  return l;
}

Duration_t seconds(double s) {
  const double whole = std::floor(s);
  return Duration_t(static_cast<int32_t>(whole), static_cast<uint32_t>((s - whole) * 1e9));
}

uint16_t port_param(int32_t v, const char* field, const NetworkProfile& profile) {
  if (v < 0 || v > 65535)
    throw std::runtime_error(fmt::format(
        "fastdds: network profile '{}': {} = {} does not fit an RTPS port parameter (0..65535)",
        profile.name, field, v));
  return static_cast<uint16_t>(v);
}

}  // namespace

// Starts from a default-constructed DomainParticipantQos, never from
// DomainParticipantFactory::get_default_participant_qos(): the latter is what Fast fills from an
// XML profile (FASTRTPS_DEFAULT_PROFILES_FILE, or DEFAULT_FASTRTPS_PROFILES.xml in the working
// directory) and would otherwise decide transports, locators, ports and discovery.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(int32_t domain_id,
                                                             const NetworkProfile& profile,
                                                             const DiscoveryScope& scope) {
  eprosima::fastdds::dds::DomainParticipantQos q;
  q.name(fmt::format("ridanet/fastdds/d{}", domain_id));

  // One UDPv4 transport on the profile's interface. No builtin transports: they would add
  // shared memory (/dev/shm) and UDPv4 on every interface (DDS-NOTES).
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList = {profile.interface_address};
  // Only initial peers with port 0 expand to a range of indices; every peer below has its port.
  udp->maxInitialPeersRange = 1;
  udp->receiveBufferSize = kSocketReceiveBufferBytes;
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.clear();
  q.transport().user_transports.push_back(udp);

  auto& wire = q.wire_protocol();
  // A tool: the next free index (Fast counts per process; a taken port moves it up, at most
  // into the tool range). A station: its own index, and failing beats moving silently to
  // ports its neighbours do not announce to.
  wire.participant_id = scope.participant_index;
  wire.port.portBase = port_param(profile.port_base, "port_base", profile);
  wire.port.domainIDGain = port_param(profile.domain_gain, "domain_gain", profile);
  wire.port.participantIDGain = port_param(profile.participant_gain, "participant_gain", profile);
  // RTPS 2.2 9.6.1.1 offsets d0..d3 (Fast's defaults, spelled out: Cyclone uses the same ones).
  wire.port.offsetd0 = 0;
  wire.port.offsetd1 = 10;
  wire.port.offsetd2 = 1;
  wire.port.offsetd3 = 11;

  auto& builtin = wire.builtin;
  builtin.discovery_config.discoveryProtocol =
      eprosima::fastrtps::rtps::DiscoveryProtocol_t::SIMPLE;
  builtin.discovery_config.use_SIMPLE_EndpointDiscoveryProtocol = true;
  builtin.discovery_config.leaseDuration = seconds(profile.participant_lease_s);
  builtin.discovery_config.leaseDuration_announcementperiod =
      seconds(profile.participant_lease_s / kAnnouncementsPerLease);
  builtin.use_WriterLivelinessProtocol = true;  // automatic liveliness of writers
  // When the ports of index i are taken (another process), Fast tries index i+1, ... this many
  // times (Fast's default is 100).
  builtin.mutation_tries =
      scope.is_tool() ? static_cast<uint32_t>(DiscoveryScope::kToolIndices - 1) : 0U;
  builtin.avoid_builtin_multicast = true;

  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficUnicastLocatorList.push_back(udpv4(profile.interface_address));
  builtin.metatrafficMulticastLocatorList.clear();  // no multicast anywhere
  builtin.initialPeersList.clear();
  for (const auto& peer : profile.peers)
    for (const auto i : scope.announce_to(profile))
      builtin.initialPeersList.push_back(
          udpv4(peer, discovery_unicast_port(profile, domain_id, i)));

  wire.default_unicast_locator_list.clear();
  wire.default_unicast_locator_list.push_back(udpv4(profile.interface_address));
  wire.default_multicast_locator_list.clear();
  apply_security(q, profile.security);
  return q;
}

std::string environment_override() {
  // Fast 2.9 turns a SIMPLE-discovery participant into a discovery-server client when this is
  // set (measured: two participants in one process then never discover each other).
  if (const char* v = std::getenv("ROS_DISCOVERY_SERVER"); v != nullptr && *v != '\0')
    return fmt::format(
        "environment variable ROS_DISCOVERY_SERVER='{}' would make Fast DDS a discovery-server "
        "client instead of using the bus's unicast peers; unset it",
        v);
  if (const char* v = std::getenv("FASTDDS_ENVIRONMENT_FILE"); v != nullptr && *v != '\0')
    return fmt::format(
        "environment variable FASTDDS_ENVIRONMENT_FILE='{}' can set ROS_DISCOVERY_SERVER for "
        "Fast DDS behind the bus's back; unset it",
        v);
  return {};
}

}  // namespace ridanet::bus::fast
