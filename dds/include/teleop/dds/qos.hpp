#pragma once
// Qos: an owning, copyable dds_qos_t with a chainable builder, e.g.
//   Qos().reliable(DDS_MSECS(10)).keep_all().ignore_local(DDS_IGNORELOCAL_PARTICIPANT)
#include <dds/dds.h>

#include <string>
#include <vector>

namespace teleop::dds {

class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;

  /// Reliable delivery; a writer blocks at most `max_blocking_time` when its history is full.
  Qos& reliable(dds_duration_t max_blocking_time = DDS_MSECS(10));
  Qos& best_effort();
  Qos& keep_last(int depth);
  Qos& keep_all();
  Qos& durability(dds_durability_kind_t kind);
  Qos& volatile_durability() { return durability(DDS_DURABILITY_VOLATILE); }
  Qos& transient_local() { return durability(DDS_DURABILITY_TRANSIENT_LOCAL); }
  Qos& liveliness(dds_liveliness_kind_t kind, dds_duration_t lease);
  /// Do not deliver samples from writers in the same participant/process (relay loop guard).
  Qos& ignore_local(dds_ignorelocal_kind_t kind);
  Qos& partition(const std::string& name) { return partitions({name}); }
  Qos& partitions(const std::vector<std::string>& names);
  /// A named string property (dds_qset_prop), e.g. the participant's "dds.sec.*" security settings.
  Qos& property(const std::string& name, const std::string& value);
  /// DDS_LENGTH_UNLIMITED (-1) for no limit.
  Qos& resource_limits(int max_samples, int max_instances, int max_samples_per_instance);

  const dds_qos_t* get() const { return q_; }

  // Read-back helpers (used to validate a writer's QoS).
  bool is_reliable(dds_duration_t* max_blocking_time = nullptr) const;

 private:
  dds_qos_t* q_;
};

}  // namespace teleop::dds
