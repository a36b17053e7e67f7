#include "truth_taps.hpp"

#include <filesystem>

namespace pats::operator_app {

std::optional<sim::SceneTruth> readTruthIfWritten(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  return sim::readSceneTruthFile(path);
}

}  // namespace pats::operator_app
