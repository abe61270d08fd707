#include "teleop/dds/matched.hpp"

#include <thread>

#include "teleop/dds/error.hpp"

namespace teleop::dds {

std::uint32_t writer_matched_count(dds_entity_t writer) {
  dds_publication_matched_status_t st{};
  check(dds_get_publication_matched_status(writer, &st), "dds_get_publication_matched_status");
  return st.current_count;
}

std::uint32_t reader_matched_count(dds_entity_t reader) {
  dds_subscription_matched_status_t st{};
  check(dds_get_subscription_matched_status(reader, &st), "dds_get_subscription_matched_status");
  return st.current_count;
}

void sleep_briefly() { std::this_thread::sleep_for(std::chrono::milliseconds(1)); }

}  // namespace teleop::dds
