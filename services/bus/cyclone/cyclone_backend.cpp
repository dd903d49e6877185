// Cyclone DDS 0.10 backend of the bus (C API; Debian ships no Cyclone C++ binding).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <fmt/format.h>

#include <bit>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "ridanet_bus_gen/cyclone_convert.hpp"
#include "services/bus/bind_report.hpp"
#include "services/bus/cyclone/cyclone_config.hpp"
#include "services/bus/detail/backends.hpp"

namespace ridanet::bus::cyclone {
namespace {

// kXcdr1 of dds/ddsi/q_protocol.h (an internal header): XCDR1.
constexpr uint32_t kXcdr1 = 1;

std::string rc_text(dds_return_t rc) {
  return fmt::format("{} ({})", dds_strretcode(rc), rc);
}

// A process creates each domain once, with the bus' configuration; later participants of that
// domain in the same process share it and must use the same profile.
dds_entity_t ensure_domain(int32_t domain_id, const NetworkProfile& profile,
                           const DiscoveryScope& scope) {
  static std::mutex mu;
  static std::map<int32_t, std::pair<std::string, dds_entity_t>> domains;
  const std::string xml = config_xml(profile, domain_id, scope);
  std::lock_guard lk(mu);
  if (auto it = domains.find(domain_id); it != domains.end()) {
    if (it->second.first != xml)
      throw std::runtime_error(fmt::format(
          "bus/cyclonedds: domain {} already exists in this process with another network "
          "profile or discovery scope (now {}); use one of each per domain per process",
          domain_id, scope.describe()));
    return it->second.second;
  }
  const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain_id), xml.c_str());
  if (d < 0)
    throw std::runtime_error(
        fmt::format("bus/cyclonedds: cannot create domain {} with network profile '{}': {}",
                    domain_id, profile.name, rc_text(d)));
  domains.emplace(domain_id, std::make_pair(xml, d));
  return d;
}

struct QosDeleter {
  void operator()(dds_qos_t* q) const { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

QosPtr endpoint_qos(const Qos& q) {
  QosPtr qos(dds_create_qos());
  dds_qset_reliability(qos.get(),
                       q.reliability == Reliability::reliable ? DDS_RELIABILITY_RELIABLE
                                                              : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_SECS(1));
  dds_qset_history(qos.get(),
                   q.history == History::keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST,
                   q.depth);
  dds_qset_durability(qos.get(), q.durability == Durability::transient_local
                                     ? DDS_DURABILITY_TRANSIENT_LOCAL
                                     : DDS_DURABILITY_VOLATILE);
  if (q.liveliness_lease)
    dds_qset_liveliness(qos.get(),
                        q.liveliness == Liveliness::manual_by_topic ? DDS_LIVELINESS_MANUAL_BY_TOPIC
                                                                    : DDS_LIVELINESS_AUTOMATIC,
                        q.liveliness_lease->count());
  if (q.deadline) dds_qset_deadline(qos.get(), q.deadline->count());
  // XCDR1: the representation Fast DDS 2.9 interoperates with (DDS-NOTES).
  dds_data_representation_id_t rep[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(qos.get(), 1, rep);
  return qos;
}

std::string partition_key(const std::vector<std::string>& parts) {
  std::string k;
  for (const auto& p : parts) k += p + '\x1f';
  return k;
}

class CycloneParticipant final : public detail::ParticipantImpl {
 public:
  CycloneParticipant(int32_t domain_id, const NetworkProfile& profile, const DiscoveryScope& scope)
      : domain_id_(domain_id), profile_(profile) {
    const std::string device = interface_name_for(profile.interface_address);
    if (device.empty())
      throw std::runtime_error(fmt::format(
          "bus/cyclonedds: interface_address {} of profile '{}' is on no interface of this host",
          profile.interface_address, profile.name));
    static std::mutex creation_mu;
    std::lock_guard lk(creation_mu);
    const std::vector<int> known = socket_fds_of_this_process();
    ensure_domain(domain_id, profile, scope);
    participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id), nullptr, nullptr);
    // Cyclone binds its receive sockets to INADDR_ANY whatever the configuration says; tie
    // them to the profile's interface so nothing from another interface reaches them. Only a
    // participant that opened sockets has any to tie: a further participant of a domain this
    // process already has opens none, and reading the kernel's tables for it is what cost.
    if (participant_ >= 0 && socket_fds_of_this_process() != known) {
      try {
        tie_new_wildcard_sockets(known, device);
      } catch (const std::exception& e) {
        dds_delete(participant_);
        throw std::runtime_error(fmt::format("bus/cyclonedds: {}", e.what()));
      }
    }
    if (participant_ < 0)
      throw std::runtime_error(fmt::format(
          "bus/cyclonedds: cannot create participant in domain {} (profile '{}'): {}. If it "
          "says no free participant index, raise max_participants_per_host in the profile.",
          domain_id, profile.name, rc_text(participant_)));
  }
  ~CycloneParticipant() override { dds_delete(participant_); }

  Vendor vendor() const override { return Vendor::cyclonedds; }
  int32_t domain_id() const override { return domain_id_; }
  const NetworkProfile& profile() const override { return profile_; }
  std::vector<std::string> announced_locators() const override {
    // Cyclone's C API does not expose locators; these follow from the configuration and the
    // participant index Cyclone chose (RTPS 9.6.1.1 port mapping).
    return {fmt::format("{} (configured interface; ports {}+{}·{}+{}·index)",
                        profile_.interface_address, profile_.port_base, profile_.domain_gain,
                        domain_id_, profile_.participant_gain)};
  }

  dds_entity_t topic(const std::string& name, const dds_topic_descriptor_t* desc) {
    std::lock_guard lk(mu_);
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    const dds_entity_t t = dds_create_topic(participant_, desc, name.c_str(), nullptr, nullptr);
    if (t < 0)
      throw std::runtime_error(fmt::format("bus/cyclonedds: cannot create topic '{}' ({}): {}",
                                           name, desc->m_typename, rc_text(t)));
    topics_.emplace(name, t);
    return t;
  }
  dds_entity_t publisher(const std::vector<std::string>& parts) {
    return group(parts, pubs_, true);
  }
  dds_entity_t subscriber(const std::vector<std::string>& parts) {
    return group(parts, subs_, false);
  }

 private:
  dds_entity_t group(const std::vector<std::string>& parts, std::map<std::string, dds_entity_t>& m,
                     bool pub) {
    std::lock_guard lk(mu_);
    const auto key = partition_key(parts);
    if (auto it = m.find(key); it != m.end()) return it->second;
    QosPtr q(dds_create_qos());
    if (!parts.empty()) {
      std::vector<const char*> names;
      for (const auto& p : parts) names.push_back(p.c_str());
      dds_qset_partition(q.get(), static_cast<uint32_t>(names.size()), names.data());
    }
    const dds_entity_t e = pub ? dds_create_publisher(participant_, q.get(), nullptr)
                               : dds_create_subscriber(participant_, q.get(), nullptr);
    if (e < 0)
      throw std::runtime_error(fmt::format("bus/cyclonedds: cannot create {}: {}",
                                           pub ? "publisher" : "subscriber", rc_text(e)));
    m.emplace(key, e);
    return e;
  }

  int32_t domain_id_;
  NetworkProfile profile_;
  dds_entity_t participant_ = 0;
  std::mutex mu_;
  std::map<std::string, dds_entity_t> topics_, pubs_, subs_;
};

EndpointHandle to_handle(dds_instance_handle_t ih) {
  EndpointHandle h;
  static_assert(sizeof ih <= sizeof h.value);
  std::memcpy(h.value.data(), &ih, sizeof ih);
  return h;
}

dds_instance_handle_t from_handle(const EndpointHandle& h) {
  dds_instance_handle_t ih = 0;
  std::memcpy(&ih, h.value.data(), sizeof ih);
  return ih;
}

MatchStatus to_match(uint32_t total, uint32_t current, int32_t current_change,
                     dds_instance_handle_t last) {
  return MatchStatus{static_cast<int32_t>(current), current_change, static_cast<int32_t>(total),
                     to_handle(last)};
}

template <class T>
class CycloneWriter final : public detail::WriterImpl {
  using W = typename cyclone_gen::Wire<T>::type;

 public:
  CycloneWriter(std::shared_ptr<detail::ParticipantImpl> p, const std::string& topic,
                const Qos& qos, detail::WriterHandlers h)
      : participant_(std::move(p)), handlers_(std::move(h)) {
    auto& cp = static_cast<CycloneParticipant&>(*participant_);
    const dds_entity_t t = cp.topic(topic, cyclone_gen::Wire<T>::descriptor());
    const dds_entity_t pub = cp.publisher(qos.partitions);
    auto q = endpoint_qos(qos);
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_publication_matched(l, &CycloneWriter::on_matched);
    writer_ = dds_create_writer(pub, t, q.get(), l);
    dds_delete_listener(l);
    if (writer_ < 0)
      throw std::runtime_error(
          fmt::format("bus/cyclonedds: cannot create writer on '{}': {}", topic, rc_text(writer_)));
    topic_ = topic;
  }
  ~CycloneWriter() override {
    if (writer_ > 0) dds_delete(writer_);
  }
  void write(const void* plain) override {
    W w{};
    cyclone_gen::to_wire(*static_cast<const T*>(plain), w);
    const dds_return_t rc = dds_write(writer_, &w);
    if (rc != DDS_RETCODE_OK)
      throw std::runtime_error(
          fmt::format("bus/cyclonedds: write on '{}' failed: {}", topic_, rc_text(rc)));
  }
  bool assert_liveliness() override { return dds_assert_liveliness(writer_) == DDS_RETCODE_OK; }
  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    return dds_wait_for_acks(writer_, timeout.count()) == DDS_RETCODE_OK;
  }
  // Checked and decoded by Cyclone's CDR stream code against the type's ops (bounds, sequence
  // lengths, enum ranges), then written as a sample: Cyclone has no public way to make a
  // serdata of a topic's type from bytes in 0.10 (no dds_get_entity_sertype).
  void write_serialized(std::span<const uint8_t> cdr) override {
    const dds_topic_descriptor_t* desc = cyclone_gen::Wire<T>::descriptor();
    std::vector<char> body(cdr.begin() + 4, cdr.end());
    const bool little = cdr[1] == 0x01;
    const bool bswap = little != (std::endian::native == std::endian::little);
    uint32_t off = 0;
    const auto size = static_cast<uint32_t>(body.size());
    if (body.empty() ||
        dds_stream_normalize_data(body.data(), &off, size, bswap, kXcdr1, desc->m_ops) == nullptr)
      throw std::invalid_argument(
          fmt::format("bus/cyclonedds: {} bytes are not a valid {} (XCDR1) for '{}'", cdr.size(),
                      desc->m_typename, topic_));
    W w{};
    dds_istream_t is;
    dds_istream_init(&is, size, body.data(), kXcdr1);
    dds_stream_read(&is, reinterpret_cast<char*>(&w), desc->m_ops);
    dds_istream_fini(&is);
    const dds_return_t rc = dds_write(writer_, &w);
    dds_stream_free_sample(&w, desc->m_ops);
    if (rc != DDS_RETCODE_OK)
      throw std::runtime_error(
          fmt::format("bus/cyclonedds: write on '{}' failed: {}", topic_, rc_text(rc)));
  }

 private:
  static void on_matched(dds_entity_t, const dds_publication_matched_status_t st, void* arg) {
    auto* self = static_cast<CycloneWriter*>(arg);
    if (self->handlers_.on_match)
      self->handlers_.on_match(to_match(st.total_count, st.current_count, st.current_count_change,
                                        st.last_subscription_handle));
  }
  std::shared_ptr<detail::ParticipantImpl> participant_;
  detail::WriterHandlers handlers_;
  dds_entity_t writer_ = 0;
  std::string topic_;
};

template <class T>
class CycloneReader final : public detail::ReaderImpl {
  using W = typename cyclone_gen::Wire<T>::type;

 public:
  CycloneReader(std::shared_ptr<detail::ParticipantImpl> p, const std::string& topic,
                const Qos& qos, detail::ReaderHandlers h)
      : participant_(std::move(p)), handlers_(std::move(h)) {
    auto& cp = static_cast<CycloneParticipant&>(*participant_);
    const dds_entity_t t = cp.topic(topic, cyclone_gen::Wire<T>::descriptor());
    const dds_entity_t sub = cp.subscriber(qos.partitions);
    auto q = endpoint_qos(qos);
    dds_listener_t* l = dds_create_listener(this);
    dds_lset_data_available(l, &CycloneReader::on_data);
    dds_lset_subscription_matched(l, &CycloneReader::on_matched);
    dds_lset_liveliness_changed(l, &CycloneReader::on_liveliness);
    dds_lset_requested_deadline_missed(l, &CycloneReader::on_deadline);
    reader_ = dds_create_reader(sub, t, q.get(), l);
    dds_delete_listener(l);
    if (reader_ < 0)
      throw std::runtime_error(
          fmt::format("bus/cyclonedds: cannot create reader on '{}': {}", topic, rc_text(reader_)));
  }
  // dds_delete waits for a listener callback in progress, so none runs after this.
  ~CycloneReader() override {
    if (reader_ > 0) dds_delete(reader_);
  }

  // The matched writer's QoS as discovered (a remote writer's publisher partitions travel in
  // its SEDP announcement; a local writer's are merged from its publisher).
  std::optional<std::vector<std::string>> publication_partitions(
      const EndpointHandle& writer) const override {
    dds_builtintopic_endpoint_t* ep =
        dds_get_matched_publication_data(reader_, from_handle(writer));
    if (ep == nullptr) return std::nullopt;
    std::vector<std::string> out;
    uint32_t n = 0;
    char** names = nullptr;
    if (ep->qos != nullptr && dds_qget_partition(ep->qos, &n, &names)) {
      for (uint32_t i = 0; i < n; ++i) {
        out.emplace_back(names[i]);
        dds_free(names[i]);
      }
      dds_free(names);
    }
    dds_builtintopic_free_endpoint(ep);
    return out;
  }

 private:
  static void on_data(dds_entity_t rd, void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    constexpr int kBatch = 64;
    if (self->handlers_.on_serialized) return take_serialized(rd, self);
    for (;;) {
      void* ptrs[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_take(rd, ptrs, infos, kBatch, kBatch);
      if (n <= 0) return;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        T plain;
        cyclone_gen::from_wire(*static_cast<const W*>(ptrs[i]), plain);
        SampleInfo info{infos[i].source_timestamp, to_handle(infos[i].publication_handle)};
        if (self->handlers_.on_sample) self->handlers_.on_sample(&plain, info);
      }
      dds_return_loan(rd, ptrs, n);
      if (n < kBatch) return;
    }
  }
  // The serialized samples as received (encapsulation header included).
  static void take_serialized(dds_entity_t rd, CycloneReader* self) {
    constexpr uint32_t kBatch = 64;
    std::vector<uint8_t> buf;
    for (;;) {
      ddsi_serdata* sds[kBatch] = {};
      dds_sample_info_t infos[kBatch];
      const dds_return_t n = dds_takecdr(rd, sds, kBatch, infos, DDS_ANY_STATE);
      if (n <= 0) return;
      for (dds_return_t i = 0; i < n; ++i) {
        if (infos[i].valid_data) {
          buf.resize(ddsi_serdata_size(sds[i]));
          ddsi_serdata_to_ser(sds[i], 0, buf.size(), buf.data());
          SampleInfo info{infos[i].source_timestamp, to_handle(infos[i].publication_handle)};
          // An exception must not unwind into Cyclone's C listener thread.
          try {
            self->handlers_.on_serialized(buf, info);
          } catch (const std::exception& e) {
            std::fprintf(stderr,
                         "cyclonedds reader: serialized handler threw, sample dropped: %s\n",
                         e.what());
          }
        }
        ddsi_serdata_unref(sds[i]);
      }
      if (n < static_cast<dds_return_t>(kBatch)) return;
    }
  }
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t st, void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    if (self->handlers_.on_match)
      self->handlers_.on_match(to_match(st.total_count, st.current_count, st.current_count_change,
                                        st.last_publication_handle));
  }
  static void on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t st, void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    if (self->handlers_.on_liveliness)
      self->handlers_.on_liveliness(LivelinessStatus{
          static_cast<int32_t>(st.alive_count), static_cast<int32_t>(st.not_alive_count),
          st.alive_count_change, st.not_alive_count_change, to_handle(st.last_publication_handle)});
  }
  static void on_deadline(dds_entity_t, const dds_requested_deadline_missed_status_t st,
                          void* arg) {
    auto* self = static_cast<CycloneReader*>(arg);
    if (self->handlers_.on_deadline_missed)
      self->handlers_.on_deadline_missed(
          DeadlineMissedStatus{static_cast<int32_t>(st.total_count), st.total_count_change});
  }
  std::shared_ptr<detail::ParticipantImpl> participant_;
  detail::ReaderHandlers handlers_;
  dds_entity_t reader_ = 0;
};

}  // namespace

std::shared_ptr<detail::ParticipantImpl> create_participant(int32_t domain_id,
                                                            const NetworkProfile& profile,
                                                            const DiscoveryScope& scope) {
  return std::make_shared<CycloneParticipant>(domain_id, profile, scope);
}

template <class T>
std::unique_ptr<detail::WriterImpl> make_writer(const std::shared_ptr<detail::ParticipantImpl>& p,
                                                const std::string& topic, const Qos& qos,
                                                detail::WriterHandlers handlers) {
  return std::make_unique<CycloneWriter<T>>(p, topic, qos, std::move(handlers));
}

template <class T>
std::unique_ptr<detail::ReaderImpl> make_reader(const std::shared_ptr<detail::ParticipantImpl>& p,
                                                const std::string& topic, const Qos& qos,
                                                detail::ReaderHandlers handlers) {
  return std::make_unique<CycloneReader<T>>(p, topic, qos, std::move(handlers));
}

RIDANET_FOR_EACH_TOPIC_TYPE(RIDANET_BUS_INSTANTIATE_ENDPOINTS)

}  // namespace ridanet::bus::cyclone
