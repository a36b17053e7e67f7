#pragma once
/// \file
/// \brief Move-only owner of a DDS entity handle.

#include <dds/dds.h>

#include <string_view>

namespace pats::comms {

/// \brief Owns a `dds_entity_t`, deleting it (and its children) on destruction.
class Entity {
 public:
  Entity() noexcept = default;
  /// \brief Takes ownership of `handle`; throws DdsError(what) if it is an error code.
  Entity(dds_entity_t handle, std::string_view what);
  ~Entity();
  Entity(Entity&& other) noexcept;
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;

  dds_entity_t handle() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ > 0; }
  /// \brief Deletes the entity now (idempotent).
  void reset() noexcept;

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace pats::comms
