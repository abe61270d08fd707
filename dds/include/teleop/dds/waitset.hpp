#pragma once
// Waitset: block until an attached entity triggers, with a timeout; set_trigger(true) wakes a
// waiting thread. An attached reader triggers on any status enabled in its status mask, which
// by default is all of them (subscription matched too): for data only, call
// dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS) first.
#include <dds/dds.h>

#include <cstddef>

#include "teleop/dds/entity.hpp"
#include "teleop/dds/participant.hpp"

namespace teleop::dds {

class Waitset {
 public:
  /// The attach id wait() reports when the waitset was woken by set_trigger(true).
  static constexpr dds_attach_t kTriggerId = -1;
  explicit Waitset(const Participant& participant);
  void attach(dds_entity_t entity, dds_attach_t id);
  void detach(dds_entity_t entity);
  /// Waits at most `timeout` (ns, or DDS_INFINITY). Returns the number of triggered entities
  /// (0 on timeout); up to `n` of their attach ids are written to `triggered`.
  std::size_t wait(dds_duration_t timeout, dds_attach_t* triggered = nullptr, std::size_t n = 0);
  /// Make the waitset itself triggered (true) until reset (false): wakes wait() in another thread.
  void set_trigger(bool on);
  dds_entity_t handle() const { return e_.handle(); }

 private:
  Entity e_;
};

}  // namespace teleop::dds
