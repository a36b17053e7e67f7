#include "pats/executor/held_object_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace pats::executor {

namespace {

constexpr const char* kMagic = "pats-held-object 1";

std::string numbers(const double* values, int n) {
  std::ostringstream out;
  out.precision(17);
  for (int i = 0; i < n; ++i) out << (i ? " " : "") << values[i];
  return out.str();
}

std::vector<double> parseNumbers(const std::string& text, std::size_t expected, const std::string& key) {
  std::istringstream in(text);
  std::vector<double> values;
  double v = 0.0;
  while (in >> v) values.push_back(v);
  if (values.size() != expected || !in.eof()) {
    throw std::runtime_error("held-object file: '" + key + "' needs " + std::to_string(expected) + " numbers");
  }
  for (const double x : values) {
    if (!std::isfinite(x)) throw std::runtime_error("held-object file: '" + key + "' is not finite");
  }
  return values;
}

}  // namespace

void saveHeldObject(const std::string& path, const PlannedGrasp& held) {
  const grasp::HeldObject& o = held.held;
  std::ostringstream text;
  text.precision(17);
  text << kMagic << "\n";
  text << "type " << (held.geometry.type == grasp::GraspType::Side ? "side" : "top") << "\n";
  text << "width " << held.geometry.width << "\n";
  text << "preshape " << held.preshape << "\n";
  text << "tcp_height_above_bottom " << o.tcpHeightAboveBottom << "\n";
  const Eigen::Matrix3d r = o.tcpOrientation;
  text << "tcp_orientation " << numbers(r.data(), 9) << "\n";
  const Eigen::Matrix4d box = o.tcpFromBox.matrix();
  text << "tcp_from_box " << numbers(box.data(), 16) << "\n";
  text << "box_half_extents " << numbers(o.boxHalfExtents.data(), 3) << "\n";
  const std::string body = text.str();
  const std::string temporary = path + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot write " + temporary + ": " + std::strerror(errno));
  const bool written = ::write(fd, body.data(), body.size()) == static_cast<ssize_t>(body.size()) && ::fsync(fd) == 0;
  ::close(fd);
  if (!written || std::rename(temporary.c_str(), path.c_str()) != 0) {
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
}

std::optional<PlannedGrasp> loadHeldObject(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    if (errno == ENOENT) return std::nullopt;
    throw std::runtime_error("cannot read " + path + ": " + std::strerror(errno));
  }
  std::string line;
  if (!std::getline(in, line) || line != kMagic) throw std::runtime_error(path + " is not a held-object file");
  std::map<std::string, std::string> fields;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    if (space == std::string::npos) throw std::runtime_error(path + ": malformed line '" + line + "'");
    fields[line.substr(0, space)] = line.substr(space + 1);
  }
  auto field = [&](const std::string& key) -> const std::string& {
    const auto it = fields.find(key);
    if (it == fields.end()) throw std::runtime_error(path + ": no '" + key + "'");
    return it->second;
  };
  PlannedGrasp out;
  const std::string& type = field("type");
  if (type != "top" && type != "side") throw std::runtime_error(path + ": unknown grasp type '" + type + "'");
  out.geometry.type = type == "side" ? grasp::GraspType::Side : grasp::GraspType::Top;
  out.held.type = out.geometry.type;
  out.geometry.width = parseNumbers(field("width"), 1, "width")[0];
  out.preshape = parseNumbers(field("preshape"), 1, "preshape")[0];
  out.held.tcpHeightAboveBottom = parseNumbers(field("tcp_height_above_bottom"), 1, "tcp_height_above_bottom")[0];
  const auto r = parseNumbers(field("tcp_orientation"), 9, "tcp_orientation");
  out.held.tcpOrientation = Eigen::Map<const Eigen::Matrix3d>(r.data());
  const auto box = parseNumbers(field("tcp_from_box"), 16, "tcp_from_box");
  out.held.tcpFromBox.matrix() = Eigen::Map<const Eigen::Matrix4d>(box.data());
  const auto extents = parseNumbers(field("box_half_extents"), 3, "box_half_extents");
  out.held.boxHalfExtents = Eigen::Vector3d(extents[0], extents[1], extents[2]);
  return out;
}

void clearHeldObject(const std::string& path) { ::unlink(path.c_str()); }

}  // namespace pats::executor
