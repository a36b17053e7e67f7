#pragma once
/// \file
/// \brief What the hand holds, kept in a small text file so that a restarted executor can
/// place the object its predecessor picked: the grasp's type and width, the hand's preshape and
/// the held object's geometry relative to the TCP (grasp::HeldObject, camera frame — the camera
/// is fixed to the robot's world). One "key value…" line per field; written to a temporary file,
/// flushed and renamed, so a kill never leaves half a record.
///
/// Threading: free functions; callers serialise writes to one path.

#include <optional>
#include <string>

#include "pats/executor/task_planner.hpp"

namespace pats::executor {

/// \brief Writes `held` to `path` atomically. \throws std::runtime_error when it cannot.
void saveHeldObject(const std::string& path, const PlannedGrasp& held);
/// \brief The grasp kept at `path` (only the fields saveHeldObject writes are set), nullopt when
/// there is no file. \throws std::runtime_error for a file that cannot be read or parsed.
std::optional<PlannedGrasp> loadHeldObject(const std::string& path);
/// \brief Removes the file (no error when there is none).
void clearHeldObject(const std::string& path);

}  // namespace pats::executor
