#include "pats/motion/collision_scene.hpp"

#include <algorithm>
#include <cstdio>
#include <set>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

namespace pats::motion {

namespace {

std::shared_ptr<fcl::CollisionGeometryd> makeGeometry(const CollisionShape& shape) {
  switch (shape.kind) {
    case CollisionShape::Kind::Box:
      return std::make_shared<fcl::Boxd>(shape.size.x(), shape.size.y(), shape.size.z());
    case CollisionShape::Kind::Sphere:
      return std::make_shared<fcl::Sphered>(shape.size.x());
    case CollisionShape::Kind::Cylinder:
      return std::make_shared<fcl::Cylinderd>(shape.size.x(), shape.size.y());
    case CollisionShape::Kind::Mesh:
      break;
  }
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(shape.mesh.triangles.size());
  for (const auto& t : shape.mesh.triangles)
    triangles.emplace_back(static_cast<std::size_t>(t.x()), static_cast<std::size_t>(t.y()),
                           static_cast<std::size_t>(t.z()));
  bvh->beginModel();
  bvh->addSubModel(shape.mesh.vertices, triangles);
  bvh->endModel();
  return bvh;
}

bool collide(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  if (!a.getAABB().overlap(b.getAABB())) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  return result.isCollision();
}

// Where two colliding objects touch (base frame): the first contact's position, or the middle
// of their bounding boxes' overlap when FCL gives no contact.
Eigen::Vector3d contactPoint(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd request(1, true);
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  if (result.numContacts() > 0) return result.getContact(0).pos;
  const Eigen::Vector3d lo = a.getAABB().min_.cwiseMax(b.getAABB().min_);
  const Eigen::Vector3d hi = a.getAABB().max_.cwiseMin(b.getAABB().max_);
  return 0.5 * (lo + hi);
}

}  // namespace

std::string CollisionReport::describe() const {
  std::string text = first + " – " + second;
  if (where.allFinite()) {
    char at[64];
    std::snprintf(at, sizeof at, " at (%.2f, %.2f, %.2f) m", where.x(), where.y(), where.z());
    text += at;
  }
  return text;
}

struct CollisionScene::Impl {
  struct LinkObjects {
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
    std::vector<Eigen::Isometry3d> origins;
    bool movable = true;
  };
  std::vector<LinkObjects> links;
  std::vector<std::pair<std::size_t, std::size_t>> selfPairs;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> environment;
  std::unique_ptr<fcl::CollisionObjectd> held;  ///< the held box, placed with the TCP
  std::vector<std::string> environmentNames;
};

CollisionScene::CollisionScene(std::shared_ptr<const ArmModel> model)
    : model_(std::move(model)), impl_(std::make_unique<Impl>()) {
  const auto& links = model_->collisionLinks();
  for (const auto& link : links) {
    Impl::LinkObjects objects;
    objects.movable = link.chainFrame >= 0;
    for (const auto& shape : link.shapes) {
      objects.objects.push_back(std::make_unique<fcl::CollisionObjectd>(makeGeometry(shape)));
      objects.origins.push_back(shape.origin);
    }
    impl_->links.push_back(std::move(objects));
  }
  std::set<std::pair<std::string, std::string>> disabled(model_->disabledPairs().begin(),
                                                         model_->disabledPairs().end());
  for (std::size_t i = 0; i < links.size(); ++i) {
    for (std::size_t j = i + 1; j < links.size(); ++j) {
      const auto key = links[i].name < links[j].name ? std::make_pair(links[i].name, links[j].name)
                                                     : std::make_pair(links[j].name, links[i].name);
      // Two links fixed to the base never move relative to each other.
      if (!impl_->links[i].movable && !impl_->links[j].movable) continue;
      if (!disabled.count(key)) impl_->selfPairs.emplace_back(i, j);
    }
  }
}

CollisionScene::~CollisionScene() = default;

std::size_t CollisionScene::enabledSelfPairs() const { return impl_->selfPairs.size(); }

namespace {
constexpr const char* kEnvironmentName = "environment";
constexpr const char* kTargetName = "target object";
}  // namespace

std::size_t CollisionScene::setEnvironmentCloud(const EnvironmentCloud& cloud,
                                                const Eigen::Vector3d& graspPoint,
                                                const EnvironmentParams& params) {
  // Drop the previous octrees (boxes stay).
  for (std::size_t i = 0; i < impl_->environment.size();) {
    if (impl_->environmentNames[i] == kEnvironmentName || impl_->environmentNames[i] == kTargetName) {
      impl_->environment.erase(impl_->environment.begin() + static_cast<std::ptrdiff_t>(i));
      impl_->environmentNames.erase(impl_->environmentNames.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
  auto scenery = std::make_shared<octomap::OcTree>(params.resolution);
  auto target = std::make_shared<octomap::OcTree>(params.resolution);
  octomap::KeySet sceneryKeys, targetKeys;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite() || p.norm() > params.maxRange || p.norm() < params.baseClearanceRadius) continue;
    const bool isTarget = i < cloud.target.size() && cloud.target[i];
    if (isTarget && (p - graspPoint).norm() < params.targetContactRadius) continue;
    octomap::OcTreeKey key;
    const octomap::point3d point(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    if (scenery->coordToKeyChecked(point, key)) (isTarget ? targetKeys : sceneryKeys).insert(key);
  }
  auto add = [&](const std::shared_ptr<octomap::OcTree>& tree, const octomap::KeySet& keys, const char* name) {
    if (keys.empty()) return;
    for (const auto& key : keys) tree->updateNode(key, true, true);
    tree->updateInnerOccupancy();
    auto object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(tree));
    object->computeAABB();
    impl_->environment.push_back(std::move(object));
    impl_->environmentNames.emplace_back(name);
  };
  add(scenery, sceneryKeys, kEnvironmentName);
  add(target, targetKeys, kTargetName);
  return sceneryKeys.size() + targetKeys.size();
}

void CollisionScene::addBox(const Eigen::Vector3d& size, const Eigen::Isometry3d& pose, const std::string& name) {
  auto object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()));
  object->setTransform(pose);
  object->computeAABB();
  impl_->environment.push_back(std::move(object));
  impl_->environmentNames.emplace_back(name);
}

void CollisionScene::removeBoxes(const std::string& name) {
  if (name == kEnvironmentName || name == kTargetName) return;  // the octrees are not boxes
  for (std::size_t i = 0; i < impl_->environment.size();) {
    if (impl_->environmentNames[i] == name) {
      impl_->environment.erase(impl_->environment.begin() + static_cast<std::ptrdiff_t>(i));
      impl_->environmentNames.erase(impl_->environmentNames.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

void CollisionScene::setHeldBox(std::optional<HeldBox> box) {
  heldBox_ = box;
  impl_->held.reset();
  if (!box || !box->tcpFromBox.matrix().allFinite() || !box->halfExtents.allFinite() ||
      (box->halfExtents.array() <= 0.0).any()) {
    heldBox_.reset();
    return;
  }
  const Eigen::Vector3d size = 2.0 * box->halfExtents;
  impl_->held = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()));
}

void CollisionScene::clearEnvironment() {
  impl_->environment.clear();
  impl_->environmentNames.clear();
}

void CollisionScene::place(const Eigen::VectorXd& q) {
  const auto poses = model_->collisionLinkPoses(q);
  if (impl_->held) {
    impl_->held->setTransform(model_->forwardKinematics(q) * heldBox_->tcpFromBox);
    impl_->held->computeAABB();
  }
  for (std::size_t i = 0; i < impl_->links.size(); ++i) {
    auto& link = impl_->links[i];
    for (std::size_t k = 0; k < link.objects.size(); ++k) {
      link.objects[k]->setTransform(poses[i] * link.origins[k]);
      link.objects[k]->computeAABB();
    }
  }
}

bool CollisionScene::checkSelf(CollisionReport* report) {
  const auto& names = model_->collisionLinks();
  for (const auto& [i, j] : impl_->selfPairs) {
    for (const auto& a : impl_->links[i].objects) {
      for (const auto& b : impl_->links[j].objects) {
        if (collide(*a, *b)) {
          if (report) *report = {true, names[i].name, names[j].name};
          return true;
        }
      }
    }
  }
  return false;
}

bool CollisionScene::checkEnvironment(CollisionReport* report) {
  const auto& names = model_->collisionLinks();
  if (impl_->held) {
    for (std::size_t e = 0; e < impl_->environment.size(); ++e) {
      if (impl_->environmentNames[e] == kTargetName) continue;  // its own points
      if (collide(*impl_->held, *impl_->environment[e])) {
        if (report) *report = {true, "held object", impl_->environmentNames[e], contactPoint(*impl_->held, *impl_->environment[e])};
        return true;
      }
    }
  }
  for (std::size_t i = 0; i < impl_->links.size(); ++i) {
    if (!impl_->links[i].movable) continue;
    for (const auto& a : impl_->links[i].objects) {
      for (std::size_t e = 0; e < impl_->environment.size(); ++e) {
        if (targetIgnored_ && impl_->environmentNames[e] == kTargetName) continue;
        if (collide(*a, *impl_->environment[e])) {
          if (report) *report = {true, names[i].name, impl_->environmentNames[e], contactPoint(*a, *impl_->environment[e])};
          return true;
        }
      }
    }
  }
  return false;
}

bool CollisionScene::inSelfCollision(const Eigen::VectorXd& q, CollisionReport* report) {
  place(q);
  return checkSelf(report);
}

bool CollisionScene::inCollision(const Eigen::VectorXd& q, CollisionReport* report) {
  place(q);
  return checkSelf(report) || checkEnvironment(report);
}

}  // namespace pats::motion
