#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace pats::sim {

/// \brief Name of the environment variable that overrides where pats looks for `resources/`.
inline constexpr const char* kResourceDirEnv = "PATS_RESOURCE_DIR";

/// \brief The `resources/` folder, looked up in this order (first existing one with a `sim/`
/// subfolder wins):
///  1. `$PATS_RESOURCE_DIR` (for an installed tree moved elsewhere, or a developer's checkout),
///  2. `<dir of the running executable>/../share/pats/resources` (the installed layout),
///  3. the source tree's `resources/`, compiled in (build-tree executables in `<build>/bin/`
///     and tests in `<build>/tests/`).
/// \throws SimError if none exists (the message lists the places tried).
std::filesystem::path resourceDir();

/// \brief The scene names shipped with pats: cabinet1, cabinet2, tabletop.
std::vector<std::string> sceneNames();

/// \brief Path of a shipped scene's MJCF file (`resources/sim/<name>.xml`).
/// \throws SimError for an unknown name or a missing file.
std::filesystem::path scenePath(std::string_view scene_name);

}  // namespace pats::sim
