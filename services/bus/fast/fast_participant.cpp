#include "services/bus/fast/fast_participant.hpp"

#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/format.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "services/bus/fast/fast_discovery_observer.hpp"
#include "services/bus/fast/fast_endpoint_qos.hpp"
#include "services/bus/fast/fast_participant_qos.hpp"
#include "services/bus/fast/fast_return_code.hpp"

namespace ridanet::bus::fast {
namespace {

namespace dds = eprosima::fastdds::dds;

// Same-vendor discovery on loopback takes ~5 ms (DDS-NOTES); a second is ample even on two
// busy shared cores, and bounds how long `ridanet doctor` can hang.
constexpr std::chrono::milliseconds kObserveTimeout{3000};

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s.empty() ? "<default partition>" : s;
}

// Fast 2.9 creates a participant whose interface allow-list matches no interface of the host:
// it logs "All whitelist interfaces were filtered out" and then binds nothing (measured), a
// participant that silently never talks. Refuse that up front instead.
bool is_host_ipv4_address(const std::string& address) {
  in_addr want{};
  if (inet_pton(AF_INET, address.c_str(), &want) != 1) return false;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return false;
  bool found = false;
  for (const ifaddrs* i = list; i != nullptr && !found; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    sockaddr_in a{};
    std::memcpy(&a, i->ifa_addr, sizeof a);
    found = a.sin_addr.s_addr == want.s_addr;
  }
  freeifaddrs(list);
  return found;
}

// Fast 2.9's intraprocess delivery (a writer hands samples, heartbeats and ACKNACKs straight to
// readers of other participants in the same process) deadlocked a process hosting many
// participants. Measured: `ridanet up --stations 100 --stations-per-process 50 --dds fastdds`
// hung in start-up twice out of two (0 % CPU, empty logs, 0/100 matched in 300 s); gdb showed
// every Fast thread waiting for a mutex held by another participant's endpoint
// (StatefulWriter::matched_reader_add, deliver_sample_to_intraprocesses,
// intraprocess_heartbeat, process_acknack). With it off, participants of one process talk over
// the profile's UDP transport like any others, and the same run no longer hangs.
// Set once, after Fast has read its XML profiles (which may set library settings too).
void disable_intraprocess_delivery() {
  static std::once_flag once;
  std::call_once(once, [] {
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->load_profiles();
    eprosima::fastrtps::LibrarySettingsAttributes settings;
    settings.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(settings);
  });
}

// Destructors must not throw: report what could not be deleted and go on.
void report(const std::string& where, const char* what, const ReturnCode& rc) {
  if (!ok(rc))
    std::fprintf(stderr, "%s: %s failed: %s\n", where.c_str(), what, return_code_name(rc).c_str());
}

// Writers discovered by any participant of this process, by GUID (process-wide: every
// participant of the process discovers the same remote writers).
struct WriterRegistry {
  std::mutex mu;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::vector<std::string>> partitions;
};

WriterRegistry& writer_registry() {
  static WriterRegistry r;
  return r;
}

}  // namespace

void FastParticipant::DiscoveryListener::on_publisher_discovery(
    dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using Status = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  if (info.status != Status::DISCOVERED_WRITER && info.status != Status::CHANGED_QOS_WRITER) return;
  // Kept after REMOVED_WRITER: a reader may still ask about a writer that just went away.
  auto& r = writer_registry();
  std::lock_guard lk(r.mu);
  r.partitions[info.info.guid()] = info.info.m_qos.m_partition.names();
}

void FastParticipant::note_local_writer(const eprosima::fastrtps::rtps::GUID_t& writer,
                                        const std::vector<std::string>& partitions) {
  auto& r = writer_registry();
  std::lock_guard lk(r.mu);
  r.partitions[writer] = partitions;
}

std::optional<std::vector<std::string>> FastParticipant::discovered_writer_partitions(
    const eprosima::fastrtps::rtps::GUID_t& writer) {
  auto& r = writer_registry();
  std::lock_guard lk(r.mu);
  if (auto it = r.partitions.find(writer); it != r.partitions.end()) return it->second;
  return std::nullopt;
}

FastParticipant::FastParticipant(int32_t domain_id, NetworkProfile profile, DiscoveryScope scope)
    : domain_id_(domain_id), profile_(std::move(profile)), scope_(std::move(scope)) {
  if (auto err = environment_override(); !err.empty())
    throw std::runtime_error(fmt::format("{}: {}", where(), err));
  if (!is_host_ipv4_address(profile_.interface_address))
    throw std::runtime_error(fmt::format(
        "{}: interface_address {} is not an IPv4 address of any interface of this host (see "
        "`ip -4 addr`); set interface_address in the network profile to one that is",
        where(), profile_.interface_address));
  disable_intraprocess_delivery();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // Discovery callbacks only (they are not subject to the status mask).
  participant_ =
      factory->create_participant(domain_id_, participant_qos(domain_id_, profile_, scope_),
                                  &discovery_listener_, dds::StatusMask::none());
  if (participant_ == nullptr)
    throw std::runtime_error(fmt::format(
        "{}: create_participant failed (interface {}, port base {}, domain gain {}, {}); Fast "
        "DDS logs the cause above, often that the interface address is not on this host, that "
        "a fixed index's ports are taken (another run in this network namespace?) or that no "
        "free tool index is left",
        where(), profile_.interface_address, profile_.port_base, profile_.domain_gain,
        scope_.describe()));
}

FastParticipant::~FastParticipant() {
  // Endpoints are gone (each held a shared_ptr to this), so their containers can go, then the
  // topics they referenced, then the participant (Fast refuses any other order).
  for (auto& [key, pub] : publishers_)
    report(where(), "delete_publisher", participant_->delete_publisher(pub));
  for (auto& [key, sub] : subscribers_)
    report(where(), "delete_subscriber", participant_->delete_subscriber(sub));
  for (auto& [name, t] : topics_)
    report(where(), ("delete_topic " + name).c_str(), participant_->delete_topic(t));
  report(where(), "delete_participant",
         dds::DomainParticipantFactory::get_instance()->delete_participant(participant_));
}

std::string FastParticipant::where() const {
  return fmt::format("fastdds domain {} (profile '{}')", domain_id_, profile_.name);
}

// Fast 2.9's DDS API does not say which ports a participant bound: get_qos() still shows port 0
// after creation, and the RTPS layer moves to the next participant index when a port is taken.
// What the participant announces in SPDP is exact, so another participant reads it there.
std::vector<std::string> FastParticipant::announced_locators() const {
  std::lock_guard lk(locators_mu_);
  if (!locators_)
    locators_ =
        observe_announced_locators(domain_id_, profile_, participant_->guid(), kObserveTimeout);
  return *locators_;
}

dds::Topic* FastParticipant::topic(const std::string& name,
                                   const std::function<dds::TopicDataType*()>& make_type) {
  dds::TypeSupport type(make_type());
  // Type information would go out in discovery, and Cyclone 0.10 then refuses to match
  // (DDS-NOTES): the generated types carry none, and Fast must not add it.
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  const std::string type_name = type.get_type_name();

  std::lock_guard lk(mu_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    if (it->second->get_type_name() != type_name)
      throw std::runtime_error(fmt::format("{}: topic '{}' already has type {}, not {}", where(),
                                           name, it->second->get_type_name(), type_name));
    return it->second;
  }
  if (participant_->find_type(type_name).empty()) {
    if (auto rc = type.register_type(participant_); !ok(rc))
      throw std::runtime_error(fmt::format("{}: register_type {} for topic '{}' failed: {}",
                                           where(), type_name, name, return_code_name(rc)));
  }
  dds::TopicQos qos;  // default-constructed: the participant's default may come from XML
  auto* t = participant_->create_topic(name, type_name, qos, nullptr, dds::StatusMask::none());
  if (t == nullptr)
    throw std::runtime_error(
        fmt::format("{}: create_topic '{}' (type {}) failed", where(), name, type_name));
  topics_.emplace(name, t);
  return t;
}

dds::Publisher* FastParticipant::publisher(const std::vector<std::string>& partitions) {
  auto key = partition_key(partitions);
  std::lock_guard lk(mu_);
  if (auto it = publishers_.find(key); it != publishers_.end()) return it->second;
  auto* pub = participant_->create_publisher(publisher_qos(key), nullptr, dds::StatusMask::none());
  if (pub == nullptr)
    throw std::runtime_error(
        fmt::format("{}: create_publisher for partitions {} failed", where(), join(key)));
  publishers_.emplace(std::move(key), pub);
  return pub;
}

dds::Subscriber* FastParticipant::subscriber(const std::vector<std::string>& partitions) {
  auto key = partition_key(partitions);
  std::lock_guard lk(mu_);
  if (auto it = subscribers_.find(key); it != subscribers_.end()) return it->second;
  auto* sub =
      participant_->create_subscriber(subscriber_qos(key), nullptr, dds::StatusMask::none());
  if (sub == nullptr)
    throw std::runtime_error(
        fmt::format("{}: create_subscriber for partitions {} failed", where(), join(key)));
  subscribers_.emplace(std::move(key), sub);
  return sub;
}

std::shared_ptr<FastParticipant> as_fast(const std::shared_ptr<detail::ParticipantImpl>& p) {
  auto fp = std::dynamic_pointer_cast<FastParticipant>(p);
  if (!fp)
    throw std::logic_error(fmt::format("fastdds backend given a {} participant",
                                       p ? to_string(p->vendor()) : std::string_view("null")));
  return fp;
}

}  // namespace ridanet::bus::fast
