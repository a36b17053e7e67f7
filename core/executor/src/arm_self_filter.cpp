#include "pats/executor/arm_self_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace pats::executor {

namespace {

int steps(double length, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(length / spacing)));
}

void sampleTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                    double spacing, std::vector<Eigen::Vector3d>& out) {
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  const int n = steps(longest, spacing);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      const double u = static_cast<double>(i) / n;
      const double v = static_cast<double>(j) / n;
      out.push_back(a + u * (b - a) + v * (c - a));
    }
  }
}

void sampleBox(const Eigen::Vector3d& size, double spacing, std::vector<Eigen::Vector3d>& out) {
  const Eigen::Vector3d h = size / 2.0;
  for (int axis = 0; axis < 3; ++axis) {
    const int a1 = (axis + 1) % 3;
    const int a2 = (axis + 2) % 3;
    const int n1 = steps(size[a1], spacing);
    const int n2 = steps(size[a2], spacing);
    for (const double side : {-1.0, 1.0}) {
      for (int i = 0; i <= n1; ++i) {
        for (int j = 0; j <= n2; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * h[axis];
          p[a1] = -h[a1] + size[a1] * i / n1;
          p[a2] = -h[a2] + size[a2] * j / n2;
          out.push_back(p);
        }
      }
    }
  }
}

void sampleCylinder(double r, double length, double spacing, std::vector<Eigen::Vector3d>& out) {
  const int around = steps(2.0 * M_PI * r, spacing);
  const int along = steps(length, spacing);
  const int rings = steps(r, spacing);
  for (int k = 0; k < around; ++k) {
    const double t = 2.0 * M_PI * k / around;
    const Eigen::Vector2d dir(std::cos(t), std::sin(t));
    for (int i = 0; i <= along; ++i) {
      out.emplace_back(r * dir.x(), r * dir.y(), -length / 2.0 + length * i / along);
    }
    for (int i = 0; i <= rings; ++i) {
      const double rr = r * i / rings;
      out.emplace_back(rr * dir.x(), rr * dir.y(), -length / 2.0);
      out.emplace_back(rr * dir.x(), rr * dir.y(), length / 2.0);
    }
  }
}

void sampleSphere(double r, double spacing, std::vector<Eigen::Vector3d>& out) {
  const int lat = steps(M_PI * r, spacing);
  for (int i = 0; i <= lat; ++i) {
    const double phi = M_PI * i / lat;
    const int around = steps(2.0 * M_PI * r * std::sin(phi), spacing);
    for (int k = 0; k < around; ++k) {
      const double t = 2.0 * M_PI * k / around;
      out.emplace_back(r * std::sin(phi) * std::cos(t), r * std::sin(phi) * std::sin(t), r * std::cos(phi));
    }
  }
}

// Integer cell of p at edge `cell`.
Eigen::Vector3i cellOf(const Eigen::Vector3d& p, const Eigen::Vector3d& origin, double cell) {
  return ((p - origin) / cell).array().floor().cast<int>();
}

}  // namespace

ArmSelfFilter::ArmSelfFilter(std::shared_ptr<const motion::ArmModel> model, ArmSelfFilterParams params)
    : model_(std::move(model)), params_(params) {
  if (!(params_.sampleSpacing > 0.0) || !(params_.margin > 0.0) || !(params_.handRadius >= 0.0)) {
    throw std::invalid_argument("ArmSelfFilter: spacing and margin must be positive, hand radius not negative");
  }
  for (const auto& link : model_->collisionLinks()) {
    std::vector<Eigen::Vector3d> pts;
    for (const auto& shape : link.shapes) {
      std::vector<Eigen::Vector3d> local;
      switch (shape.kind) {
        case motion::CollisionShape::Kind::Mesh:
          for (const auto& t : shape.mesh.triangles) {
            sampleTriangle(shape.mesh.vertices[static_cast<std::size_t>(t[0])],
                           shape.mesh.vertices[static_cast<std::size_t>(t[1])],
                           shape.mesh.vertices[static_cast<std::size_t>(t[2])], params_.sampleSpacing, local);
          }
          break;
        case motion::CollisionShape::Kind::Box:
          sampleBox(shape.size, params_.sampleSpacing, local);
          break;
        case motion::CollisionShape::Kind::Sphere:
          sampleSphere(shape.size.x(), params_.sampleSpacing, local);
          break;
        case motion::CollisionShape::Kind::Cylinder:
          sampleCylinder(shape.size.x(), shape.size.y(), params_.sampleSpacing, local);
          break;
      }
      for (const auto& p : local) pts.push_back(shape.origin * p);
    }
    // Thin out: one sample per spacing-sized cell is enough.
    std::vector<std::pair<Eigen::Vector3i, std::size_t>> keyed;
    keyed.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      keyed.emplace_back(cellOf(pts[i], Eigen::Vector3d::Zero(), params_.sampleSpacing), i);
    }
    const auto less = [](const auto& x, const auto& y) {
      return std::lexicographical_compare(x.first.data(), x.first.data() + 3, y.first.data(), y.first.data() + 3);
    };
    std::sort(keyed.begin(), keyed.end(), less);
    std::vector<Eigen::Vector3d> thinned;
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      if (i == 0 || keyed[i].first != keyed[i - 1].first) thinned.push_back(pts[keyed[i].second]);
    }
    samples_.push_back(std::move(thinned));
  }
}

std::vector<bool> ArmSelfFilter::mark(const std::vector<Eigen::Vector3d>& points_in_base,
                                      const Eigen::VectorXd& q) const {
  std::vector<bool> out(points_in_base.size(), false);
  // The samples at q, bucketed in a dense grid of margin-sized cells over their bounding box.
  std::vector<Eigen::Vector3d> placed;
  const auto poses = model_->collisionLinkPoses(q);
  for (std::size_t k = 0; k < samples_.size() && k < poses.size(); ++k) {
    for (const auto& p : samples_[k]) placed.push_back(poses[k] * p);
  }
  const Eigen::Vector3d tcp = model_->forwardKinematics(q).translation();
  const double hand2 = params_.handRadius * params_.handRadius;
  if (placed.empty()) {
    for (std::size_t i = 0; i < points_in_base.size(); ++i) out[i] = (points_in_base[i] - tcp).squaredNorm() <= hand2;
    return out;
  }
  const double cell = params_.margin;
  Eigen::Vector3d lo = placed.front(), hi = placed.front();
  for (const auto& p : placed) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= cell;
  hi.array() += cell;
  const Eigen::Vector3i dims = cellOf(hi, lo, cell) + Eigen::Vector3i::Ones();
  const auto index = [&](const Eigen::Vector3i& c) {
    return (static_cast<std::size_t>(c.z()) * static_cast<std::size_t>(dims.y()) + static_cast<std::size_t>(c.y())) *
               static_cast<std::size_t>(dims.x()) +
           static_cast<std::size_t>(c.x());
  };
  const std::size_t cells = static_cast<std::size_t>(dims.x()) * static_cast<std::size_t>(dims.y()) *
                            static_cast<std::size_t>(dims.z());
  // Compressed rows: start[c] .. start[c + 1] index the samples of cell c.
  std::vector<std::uint32_t> start(cells + 1, 0);
  std::vector<std::size_t> cell_of(placed.size());
  for (std::size_t i = 0; i < placed.size(); ++i) {
    cell_of[i] = index(cellOf(placed[i], lo, cell));
    ++start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < cells; ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  std::vector<Eigen::Vector3d> sorted(placed.size());
  for (std::size_t i = 0; i < placed.size(); ++i) sorted[fill[cell_of[i]]++] = placed[i];

  const double margin2 = params_.margin * params_.margin;
  for (std::size_t i = 0; i < points_in_base.size(); ++i) {
    const Eigen::Vector3d& p = points_in_base[i];
    if ((p - tcp).squaredNorm() <= hand2) {
      out[i] = true;
      continue;
    }
    if ((p.array() < lo.array()).any() || (p.array() > hi.array()).any()) continue;
    const Eigen::Vector3i c = cellOf(p, lo, cell);
    bool near = false;
    for (int dz = -1; dz <= 1 && !near; ++dz) {
      for (int dy = -1; dy <= 1 && !near; ++dy) {
        for (int dx = -1; dx <= 1 && !near; ++dx) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          if ((n.array() < 0).any() || (n.array() >= dims.array()).any()) continue;
          const std::size_t k = index(n);
          for (std::uint32_t s = start[k]; s < start[k + 1]; ++s) {
            if ((sorted[s] - p).squaredNorm() <= margin2) {
              near = true;
              break;
            }
          }
        }
      }
    }
    out[i] = near;
  }
  return out;
}

}  // namespace pats::executor
