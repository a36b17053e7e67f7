#pragma once
/// \file
/// \brief Where the `pats` harnesses (trial, faults) find the programs they start: a path the
/// user gave, else next to this executable, else on PATH.

#include <filesystem>
#include <string>

namespace pats::cli {

/// \brief `given` when set (it must be executable), else `name` next to this executable or on
/// PATH. \throws std::runtime_error naming the flag to give when it is found nowhere.
std::filesystem::path program(const std::string& given, const std::string& name);

}  // namespace pats::cli
