#include "teleop/dds/writer.hpp"

namespace teleop::dds {

Qos default_writer_qos() {
  Qos q;
  q.reliable(DDS_MSECS(10)).keep_last(1).volatile_durability();
  return q;
}

void check_bounded_blocking(dds_entity_t writer, const std::string& topic_name) {
  dds_qos_t* q = dds_create_qos();
  const dds_return_t rc = dds_get_qos(writer, q);
  dds_reliability_kind_t kind = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t mbt = 0;
  const bool has = rc == DDS_RETCODE_OK && dds_qget_reliability(q, &kind, &mbt);
  dds_delete_qos(q);
  check(rc, "dds_get_qos(writer '" + topic_name + "')");
  if (has && kind == DDS_RELIABILITY_RELIABLE && (mbt < 0 || mbt > kMaxWriterBlocking))
    throw std::invalid_argument("Writer '" + topic_name + "': reliable max_blocking_time " +
                                (mbt == DDS_INFINITY ? std::string("infinite") : std::to_string(mbt) + " ns") +
                                " exceeds the 1 s bound; use Qos::reliable(max_blocking_time)");
}

}  // namespace teleop::dds
