#pragma once
// Entity: a move-only owner of a dds_entity_t; dds_delete() in the destructor.
// Deleting a child whose parent is already gone returns BAD_PARAMETER, which is ignored
// (shared/notes/cyclonedds-0.10.md section 1); declare members parent-first anyway.
#include <dds/dds.h>

namespace teleop::dds {

class Entity {
 public:
  Entity() = default;
  /// Takes ownership of a valid handle (> 0); throws std::invalid_argument otherwise.
  explicit Entity(dds_entity_t handle);
  ~Entity() { reset(); }
  Entity(Entity&& other) noexcept : handle_(other.release()) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t handle() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }
  /// dds_delete the entity (and, by Cyclone's rules, all its children) now.
  void reset();
  /// Give up ownership without deleting.
  dds_entity_t release() noexcept {
    dds_entity_t h = handle_;
    handle_ = 0;
    return h;
  }
  /// dds_get_instance_handle (e.g. to compare with dds_sample_info_t::publication_handle).
  dds_instance_handle_t instance_handle() const;

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace teleop::dds
