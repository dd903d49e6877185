// Named QoS profiles, vendor-neutral. The same Qos is given to a writer and its readers.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ridanet::bus {

enum class Reliability { best_effort, reliable };
enum class History { keep_last, keep_all };
enum class Durability { volatile_, transient_local };
// Who asserts a writer's liveliness: the vendor, through its participant (automatic: RTPS PMD
// messages to every remote participant), or the writer itself by writing (manual_by_topic: a
// write, or nothing, within each lease; no traffic beyond the writer's own samples, and only to
// its matched readers).
enum class Liveliness { automatic, manual_by_topic };

struct Qos {
  Reliability reliability = Reliability::reliable;
  History history = History::keep_last;
  int32_t depth = 1;  // keep_last depth; ignored for keep_all
  Durability durability = Durability::volatile_;
  // Liveliness with this lease: readers are told when a writer goes silent.
  std::optional<std::chrono::nanoseconds> liveliness_lease;
  Liveliness liveliness = Liveliness::automatic;
  // Writers promise and readers expect a sample at least this often.
  std::optional<std::chrono::nanoseconds> deadline;
  // Publisher/subscriber partitions (e.g. air.K). Empty = the default partition.
  std::vector<std::string> partitions;

  // Commands and survey stations: nothing lost, latest kept.
  static Qos reliable_keep_last(int32_t depth) {
    Qos q;
    q.depth = depth;
    return q;
  }
  // Unpaced bursts that must all arrive (DDS-NOTES: keep-last loses them).
  static Qos reliable_keep_all() {
    Qos q;
    q.history = History::keep_all;
    return q;
  }
  // Radio frames: the radio model decides loss, not DDS.
  static Qos best_effort(int32_t depth = 64) {
    Qos q;
    q.reliability = Reliability::best_effort;
    q.depth = depth;
    return q;
  }
  Qos& with_liveliness(std::chrono::nanoseconds lease, Liveliness kind = Liveliness::automatic) {
    liveliness_lease = lease;
    liveliness = kind;
    return *this;
  }
  Qos& with_deadline(std::chrono::nanoseconds period) {
    deadline = period;
    return *this;
  }
  Qos& in_partitions(std::vector<std::string> names) {
    partitions = std::move(names);
    return *this;
  }
  Qos& transient_local() {
    durability = Durability::transient_local;
    return *this;
  }
};

}  // namespace ridanet::bus
