#include "teleop/dds/qos.hpp"

#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace teleop::dds {

namespace {
dds_qos_t* new_qos() {
  dds_qos_t* q = dds_create_qos();
  if (!q) throw std::bad_alloc();
  return q;
}
}  // namespace

Qos::Qos() : q_(new_qos()) {}
Qos::~Qos() {
  if (q_) dds_delete_qos(q_);
}
Qos::Qos(const Qos& other) : q_(new_qos()) { dds_copy_qos(q_, other.q_); }
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) {
    if (!q_) q_ = new_qos();  // this was moved from
    dds_reset_qos(q_);
    dds_copy_qos(q_, other.q_);
  }
  return *this;
}
Qos::Qos(Qos&& other) noexcept : q_(std::exchange(other.q_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  std::swap(q_, other.q_);
  return *this;
}

Qos& Qos::reliable(dds_duration_t max_blocking_time) {
  if (max_blocking_time < 0 || max_blocking_time == DDS_INFINITY)
    throw std::invalid_argument("Qos::reliable: max_blocking_time must be finite and >= 0");
  dds_qset_reliability(q_, DDS_RELIABILITY_RELIABLE, max_blocking_time);
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(q_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::keep_last(int depth) {
  if (depth < 1) throw std::invalid_argument("Qos::keep_last: depth must be >= 1, got " + std::to_string(depth));
  dds_qset_history(q_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::keep_all() {
  dds_qset_history(q_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}
Qos& Qos::durability(dds_durability_kind_t kind) {
  dds_qset_durability(q_, kind);
  return *this;
}
Qos& Qos::liveliness(dds_liveliness_kind_t kind, dds_duration_t lease) {
  dds_qset_liveliness(q_, kind, lease);
  return *this;
}
Qos& Qos::ignore_local(dds_ignorelocal_kind_t kind) {
  dds_qset_ignorelocal(q_, kind);
  return *this;
}
Qos& Qos::property(const std::string& name, const std::string& value) {
  dds_qset_prop(q_, name.c_str(), value.c_str());  // copies both strings
  return *this;
}

Qos& Qos::partitions(const std::vector<std::string>& names) {
  std::vector<const char*> ps;
  ps.reserve(names.size());
  for (const auto& n : names) ps.push_back(n.c_str());
  dds_qset_partition(q_, static_cast<uint32_t>(ps.size()), ps.data());  // copies the strings
  return *this;
}
Qos& Qos::resource_limits(int max_samples, int max_instances, int max_samples_per_instance) {
  dds_qset_resource_limits(q_, max_samples, max_instances, max_samples_per_instance);
  return *this;
}

bool Qos::is_reliable(dds_duration_t* max_blocking_time) const {
  dds_reliability_kind_t kind;
  dds_duration_t mbt = 0;
  if (!dds_qget_reliability(q_, &kind, &mbt)) return false;  // unset: entity default applies
  if (max_blocking_time) *max_blocking_time = mbt;
  return kind == DDS_RELIABILITY_RELIABLE;
}

}  // namespace teleop::dds
