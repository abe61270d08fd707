#include "teleop/dds/entity.hpp"

#include <stdexcept>
#include <string>

#include "teleop/dds/error.hpp"

namespace teleop::dds {

Entity::Entity(dds_entity_t handle) : handle_(handle) {
  if (handle <= 0)
    throw std::invalid_argument("teleop::dds::Entity: invalid handle " + std::to_string(handle));
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = other.release();
  }
  return *this;
}

void Entity::reset() {
  if (handle_ > 0) (void)dds_delete(handle_);  // BAD_PARAMETER if a parent already deleted it
  handle_ = 0;
}

dds_instance_handle_t Entity::instance_handle() const {
  dds_instance_handle_t ih = 0;
  check(dds_get_instance_handle(handle_, &ih), "dds_get_instance_handle");
  return ih;
}

}  // namespace teleop::dds
