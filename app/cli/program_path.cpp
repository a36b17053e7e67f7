#include "program_path.hpp"

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <system_error>

namespace pats::cli {

namespace fs = std::filesystem;

namespace {

// `name` next to this executable, else on PATH; empty when neither exists.
fs::path findProgram(const std::string& name) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = self.parent_path() / name;
    if (fs::exists(beside, ec)) return beside;
  }
  if (const char* path = std::getenv("PATH")) {
    const std::string rest = path;
    std::size_t start = 0;
    while (start <= rest.size()) {
      const std::size_t end = rest.find(':', start);
      const fs::path candidate = fs::path(rest.substr(start, end - start)) / name;
      if (access(candidate.c_str(), X_OK) == 0) return candidate;
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  return {};
}

}  // namespace

fs::path program(const std::string& given, const std::string& name) {
  if (!given.empty()) {
    if (access(given.c_str(), X_OK) != 0) throw std::runtime_error(given + ": not an executable program");
    return given;
  }
  fs::path found = findProgram(name);
  if (found.empty()) {
    throw std::runtime_error(name + " not found next to pats or on PATH (give --" + name.substr(5) + "-exe)");
  }
  return found;
}

}  // namespace pats::cli
