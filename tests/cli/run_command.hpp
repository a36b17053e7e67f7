#pragma once
// Runs a shell command for the CLI tests: its stdout, and its status as pclose gives it.

#include <array>
#include <cstdio>
#include <memory>
#include <string>

namespace pats::cli::testing {

inline std::string runCommand(const std::string& command, int& status) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return out;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe.get()) != nullptr) out += buffer.data();
  status = pclose(pipe.release());
  return out;
}

}  // namespace pats::cli::testing
