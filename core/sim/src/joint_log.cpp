#include "pats/sim/joint_log.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

constexpr const char* kSimTime = "sim_time_s";
constexpr const char* kWallTime = "wall_time_s";
constexpr std::string_view kCommandedPrefix = "cmd_";
constexpr std::string_view kMeasuredPrefix = "pos_";
// Two times and 14 positions of at most ~20 characters each.
constexpr std::size_t kLineCapacity = 512;

std::vector<std::string> splitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

[[noreturn]] void malformed(const std::filesystem::path& path, std::size_t line,
                            const std::string& what) {
  throw SimError("joint log " + path.string() + " line " + std::to_string(line) + ": " + what);
}

double parseNumber(const std::string& text, const std::filesystem::path& path, std::size_t line) {
  errno = 0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE ||
      !std::isfinite(value)) {
    malformed(path, line, "'" + text + "' is not a finite number");
  }
  return value;
}

}  // namespace

JointLogWriter::JointLogWriter(const std::filesystem::path& path,
                               const std::vector<std::string>& joint_names) {
  file_ = std::fopen(path.c_str(), "we");
  if (file_ == nullptr) {
    throw SimError("joint log: cannot create " + path.string() + ": " + std::strerror(errno));
  }
  std::string header = std::string(kSimTime) + "," + kWallTime;
  for (const std::string_view prefix : {kCommandedPrefix, kMeasuredPrefix}) {
    for (const auto& name : joint_names) header.append(",").append(prefix).append(name);
  }
  header += "\n";
  if (std::fputs(header.c_str(), file_) < 0 || std::fflush(file_) != 0) {
    std::fclose(file_);
    throw SimError("joint log: cannot write " + path.string() + ": " + std::strerror(errno));
  }
}

JointLogWriter::~JointLogWriter() {
  if (file_ != nullptr) std::fclose(file_);
}

void JointLogWriter::record(const StepSample& sample, double wall_time_s) {
  if (failed_) return;
  char line[kLineCapacity];
  int length = std::snprintf(line, sizeof line, "%.6f,%.6f", sample.sim_time_s, wall_time_s);
  for (const auto* values : {&sample.commanded, &sample.measured}) {
    for (const double q : *values) {
      if (length < 0 || static_cast<std::size_t>(length) >= sizeof line) break;
      length += std::snprintf(line + length, sizeof line - static_cast<std::size_t>(length),
                              ",%.7f", q);
    }
  }
  // A line that did not fit (a non-physical value) or a failed write ends the log.
  if (length < 0 || static_cast<std::size_t>(length) >= sizeof line ||
      std::fprintf(file_, "%s\n", line) < 0) {
    failed_ = true;
    return;
  }
  if (wall_time_s - last_flush_wall_s_ >= kFlushPeriodS) {
    if (std::fflush(file_) != 0) failed_ = true;
    last_flush_wall_s_ = wall_time_s;
  }
}

JointLog readJointLog(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SimError("joint log: cannot read " + path.string());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  JointLog log;
  std::size_t begin = 0;
  std::size_t number = 0;
  std::size_t joints = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) {
      log.truncated_last_line = true;
      break;
    }
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    ++number;
    const std::vector<std::string> fields = splitCommas(line);
    if (number == 1) {
      if (fields.size() < 4 || fields.size() % 2 != 0 || fields[0] != kSimTime ||
          fields[1] != kWallTime) {
        malformed(path, number, "not a joint log header");
      }
      joints = (fields.size() - 2) / 2;
      for (std::size_t j = 0; j < joints; ++j) {
        const std::string& cmd = fields[2 + j];
        const std::string& pos = fields[2 + joints + j];
        const std::string joint = cmd.substr(std::min(cmd.size(), kCommandedPrefix.size()));
        if (cmd.rfind(kCommandedPrefix, 0) != 0 || pos != std::string(kMeasuredPrefix) + joint) {
          malformed(path, number, "column '" + cmd + "' / '" + pos + "' is not cmd_J / pos_J");
        }
        log.joint_names.push_back(joint);
      }
      continue;
    }
    if (fields.size() != 2 + 2 * joints) {
      malformed(path, number, std::to_string(fields.size()) + " fields, the header has " +
                                  std::to_string(2 + 2 * joints));
    }
    JointLogRow row;
    row.sim_time_s = parseNumber(fields[0], path, number);
    row.wall_time_s = parseNumber(fields[1], path, number);
    for (std::size_t j = 0; j < joints; ++j) {
      row.commanded.push_back(parseNumber(fields[2 + j], path, number));
      row.measured.push_back(parseNumber(fields[2 + joints + j], path, number));
    }
    log.rows.push_back(std::move(row));
  }
  if (number == 0) throw SimError("joint log " + path.string() + ": no header");
  return log;
}

std::optional<double> lastMotionWallTime(const JointLog& log, double tolerance_rad) {
  if (log.rows.empty()) return std::nullopt;
  const std::vector<double>& rest = log.rows.back().measured;
  for (std::size_t i = log.rows.size(); i-- > 0;) {
    const auto& measured = log.rows[i].measured;
    for (std::size_t j = 0; j < rest.size(); ++j) {
      if (std::abs(measured[j] - rest[j]) > tolerance_rad) return log.rows[i].wall_time_s;
    }
  }
  return log.rows.front().wall_time_s;
}

}  // namespace pats::sim
