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

ListenerHandle::~ListenerHandle() { dds_delete_listener(l); }

}  // namespace teleop::dds
