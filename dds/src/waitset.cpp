#include "teleop/dds/waitset.hpp"

#include "teleop/dds/error.hpp"

namespace teleop::dds {

Waitset::Waitset(const Participant& participant)
    : e_(check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {
  attach(e_.handle(), kTriggerId);  // a waitset only wakes on its own trigger if attached to itself
}

void Waitset::attach(dds_entity_t entity, dds_attach_t id) {
  check(dds_waitset_attach(e_.handle(), entity, id), "dds_waitset_attach");
}

void Waitset::detach(dds_entity_t entity) { check(dds_waitset_detach(e_.handle(), entity), "dds_waitset_detach"); }

std::size_t Waitset::wait(dds_duration_t timeout, dds_attach_t* triggered, std::size_t n) {
  const dds_return_t rc = dds_waitset_wait(e_.handle(), n ? triggered : nullptr, n, timeout);
  check(rc, "dds_waitset_wait");
  return static_cast<std::size_t>(rc);
}

void Waitset::set_trigger(bool on) { check(dds_waitset_set_trigger(e_.handle(), on), "dds_waitset_set_trigger"); }

}  // namespace teleop::dds
