#include "pats/comms/entity.hpp"

#include <utility>

#include "pats/comms/dds_error.hpp"

namespace pats::comms {

Entity::Entity(dds_entity_t handle, std::string_view what) : handle_(checkDds(handle, what)) {}

Entity::~Entity() { reset(); }

Entity::Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

void Entity::reset() noexcept {
  if (handle_ > 0) {
    // A parent deleted first has already taken this entity with it; that is not an error here.
    (void)dds_delete(handle_);
  }
  handle_ = 0;
}

}  // namespace pats::comms
