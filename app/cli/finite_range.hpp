#pragma once
/// \file
/// \brief The check of the command line's floating-point options: a finite number inside
/// [lo, hi]. CLI::Range alone lets NaN through (every comparison with NaN is false).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

namespace pats::cli {

inline CLI::Validator finiteRange(double lo, double hi) {
  std::ostringstream range;
  range << "[" << lo << ", " << hi << "]";
  const std::string inside = range.str();
  return CLI::Validator(
      [lo, hi, inside](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || v < lo ||
            v > hi)
          return "'" + text + "' is not a finite number in " + inside;
        return {};
      },
      "FINITE in " + inside);
}

}  // namespace pats::cli
