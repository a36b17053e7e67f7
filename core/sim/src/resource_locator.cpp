#include "pats/sim/resource_locator.hpp"

#include <array>
#include <cstdlib>
#include <system_error>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

constexpr std::array<const char*, 3> kSceneNames = {"cabinet1", "cabinet2", "tabletop"};
constexpr const char* kSimSubdir = "sim";

bool hasSimFolder(const std::filesystem::path& dir) {
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_directory(dir / kSimSubdir, ec);
}

std::filesystem::path installedDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return exe.parent_path().parent_path() / "share" / "pats" / "resources";
}

}  // namespace

std::filesystem::path resourceDir() {
  std::string tried;
  if (const char* env = std::getenv(kResourceDirEnv); env != nullptr && *env != '\0') {
    const std::filesystem::path dir(env);
    if (hasSimFolder(dir)) return dir;
    tried += " $";
    tried += kResourceDirEnv;
    tried += '=';
    tried += dir.string();
  }
  if (const auto dir = installedDir(); hasSimFolder(dir)) return dir;
  tried += ' ';
  tried += installedDir().string();
  const std::filesystem::path source_dir(PATS_SIM_SOURCE_RESOURCE_DIR);
  if (hasSimFolder(source_dir)) return source_dir;
  tried += ' ';
  tried += source_dir.string();
  throw SimError("pats resources not found (need a folder with sim/ inside); tried:" + tried);
}

std::vector<std::string> sceneNames() { return {kSceneNames.begin(), kSceneNames.end()}; }

std::filesystem::path scenePath(std::string_view scene_name) {
  bool known = false;
  for (const char* name : kSceneNames) known = known || scene_name == name;
  if (!known) {
    std::string list;
    for (const char* name : kSceneNames) list += std::string(list.empty() ? "" : ", ") + name;
    throw SimError("unknown scene '" + std::string(scene_name) + "' (known: " + list + ")");
  }
  auto path = resourceDir() / kSimSubdir / (std::string(scene_name) + ".xml");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw SimError("scene file missing: " + path.string());
  }
  return path;
}

}  // namespace pats::sim
