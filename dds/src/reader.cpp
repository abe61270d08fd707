#include "teleop/dds/reader.hpp"

#include <new>

namespace teleop::dds {

Qos default_reader_qos() {
  Qos q;
  q.reliable().keep_last(1).volatile_durability();
  return q;
}

ListenerHandle::ListenerHandle(dds_on_data_available_fn fn, void* arg) : l(dds_create_listener(nullptr)) {
  if (!l) throw std::bad_alloc();
  dds_lset_data_available_arg(l, fn, arg, true);
}

void ListenerHandle::add_writer_status(dds_on_subscription_matched_fn matched, dds_on_liveliness_changed_fn liveliness,
                                       void* arg) {
  dds_lset_subscription_matched_arg(l, matched, arg, true);
  dds_lset_liveliness_changed_arg(l, liveliness, arg, true);
}

ListenerHandle::~ListenerHandle() { dds_delete_listener(l); }

}  // namespace teleop::dds
