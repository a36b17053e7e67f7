#include "pats/motion/arm_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "kdl_conversions.hpp"
#include "pats/motion/outcome.hpp"

namespace pats::motion {

namespace {

std::string readFile(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw MotionError(std::string("cannot open ") + what + " '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A minimal YAML reader for limit files: nested "key: value" maps by indentation, flattened to
// "a.b.c" → "value". Enough for franka_ros' and MoveIt's joint_limits.yaml; lists are not needed.
std::map<std::string, std::string> flattenYaml(const std::string& text) {
  std::map<std::string, std::string> flat;
  std::vector<std::pair<std::size_t, std::string>> stack;  // (indent, key)
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    const auto colon = line.find(':', first);
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(first, colon - first);
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(" \t"));
    value.erase(value.find_last_not_of(" \t\r") + 1);
    while (!stack.empty() && stack.back().first >= first) stack.pop_back();
    std::string path;
    for (const auto& [indent, k] : stack) path += k + ".";
    path += key;
    if (value.empty())
      stack.emplace_back(first, key);
    else
      flat[path] = value;
  }
  return flat;
}

void applyLimitFile(const std::string& path, const std::string& prefix,
                    std::vector<JointLimit>& limits) {
  const auto flat = flattenYaml(readFile(path, "joint limit file"));
  auto number = [&](const std::string& key, double& target) {
    const auto it = flat.find(key);
    if (it == flat.end()) return;
    try {
      target = std::stod(it->second);
    } catch (const std::exception&) {
      throw MotionError("joint limit file '" + path + "': '" + key + "' is not a number");
    }
  };
  for (JointLimit& limit : limits) {
    std::vector<std::string> names{limit.name};
    if (!prefix.empty() && limit.name.rfind(prefix, 0) == 0) names.push_back(limit.name.substr(prefix.size()));
    for (const auto& n : names) {
      number(n + ".limit.lower", limit.lower);  // franka_ros
      number(n + ".limit.upper", limit.upper);
      number(n + ".limit.velocity", limit.maxVelocity);
      number("joint_limits." + n + ".min_position", limit.lower);  // MoveIt
      number("joint_limits." + n + ".max_position", limit.upper);
      number("joint_limits." + n + ".max_velocity", limit.maxVelocity);
      number("joint_limits." + n + ".max_acceleration", limit.maxAcceleration);
    }
  }
}

std::vector<std::pair<std::string, std::string>> srdfDisabledPairs(const std::string& path) {
  std::string text = readFile(path, "SRDF");
  text = std::regex_replace(text, std::regex("<!--[\\s\\S]*?-->"), "");
  std::vector<std::pair<std::string, std::string>> pairs;
  const std::regex element("<disable_collisions([^>]*)/?>");
  const std::regex link1("link1\\s*=\\s*\"([^\"]*)\"");
  const std::regex link2("link2\\s*=\\s*\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), element); it != std::sregex_iterator(); ++it) {
    const std::string attributes = (*it)[1];
    std::smatch a, b;
    if (std::regex_search(attributes, a, link1) && std::regex_search(attributes, b, link2))
      pairs.emplace_back(a[1], b[1]);
  }
  return pairs;
}

// SRDF group states as joint name → value maps, by state name.
std::map<std::string, std::map<std::string, double>> srdfGroupStates(const std::string& path) {
  std::string text = readFile(path, "SRDF");
  text = std::regex_replace(text, std::regex("<!--[\\s\\S]*?-->"), "");
  std::map<std::string, std::map<std::string, double>> states;
  const std::regex state("<group_state([^>]*)>([\\s\\S]*?)</group_state>");
  const std::regex name("name\\s*=\\s*\"([^\"]*)\"");
  const std::regex joint("<joint([^>]*)/>");
  const std::regex value("value\\s*=\\s*\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), state); it != std::sregex_iterator(); ++it) {
    const std::string attributes = (*it)[1];
    const std::string body = (*it)[2];
    std::smatch n;
    if (!std::regex_search(attributes, n, name)) continue;
    auto& joints = states[n[1]];
    for (auto j = std::sregex_iterator(body.begin(), body.end(), joint); j != std::sregex_iterator(); ++j) {
      const std::string ja = (*j)[1];
      std::smatch jn, jv;
      if (std::regex_search(ja, jn, name) && std::regex_search(ja, jv, value)) {
        try {
          joints[jn[1]] = std::stod(jv[1]);
        } catch (const std::exception&) {
          throw MotionError("SRDF '" + path + "': group state '" + std::string(n[1]) + "' has a bad value");
        }
      }
    }
  }
  return states;
}

Eigen::Isometry3d toEigen(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

Eigen::Vector3d toEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

// Transform across a joint at position q: origin, then the motion about / along the axis.
Eigen::Isometry3d jointTransform(const urdf::Joint& joint, double q) {
  Eigen::Isometry3d t = toEigen(joint.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis = toEigen(joint.axis);
  if (joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS)
    t.rotate(Eigen::AngleAxisd(q, axis.normalized()));
  else if (joint.type == urdf::Joint::PRISMATIC)
    t.translate(q * axis);
  return t;
}

std::string resolveMeshUri(const std::string& uri, const ArmModelConfig& config) {
  for (const auto& [prefix, replacement] : config.meshUriPrefixes) {
    if (uri.rfind(prefix, 0) == 0) return replacement + uri.substr(prefix.size());
  }
  const std::string file = "file://";
  if (uri.rfind(file, 0) == 0) return uri.substr(file.size());
  if (uri.rfind("package://", 0) == 0)
    throw MotionError("mesh URI '" + uri + "' has no entry in ArmModelConfig::meshUriPrefixes");
  return uri;
}

std::vector<CollisionShape> loadShapes(const urdf::Link& link, const ArmModelConfig& config) {
  std::vector<CollisionShape> shapes;
  for (const auto& collision : link.collision_array) {
    if (!collision || !collision->geometry) continue;
    CollisionShape shape;
    shape.origin = toEigen(collision->origin);
    switch (collision->geometry->type) {
      case urdf::Geometry::MESH: {
        const auto& mesh = dynamic_cast<const urdf::Mesh&>(*collision->geometry);
        shape.kind = CollisionShape::Kind::Mesh;
        shape.mesh = loadStl(resolveMeshUri(mesh.filename, config), toEigen(mesh.scale));
        break;
      }
      case urdf::Geometry::BOX:
        shape.kind = CollisionShape::Kind::Box;
        shape.size = toEigen(dynamic_cast<const urdf::Box&>(*collision->geometry).dim);
        break;
      case urdf::Geometry::SPHERE:
        shape.kind = CollisionShape::Kind::Sphere;
        shape.size.x() = dynamic_cast<const urdf::Sphere&>(*collision->geometry).radius;
        break;
      case urdf::Geometry::CYLINDER: {
        const auto& c = dynamic_cast<const urdf::Cylinder&>(*collision->geometry);
        shape.kind = CollisionShape::Kind::Cylinder;
        shape.size = Eigen::Vector3d(c.radius, c.length, 0.0);
        break;
      }
    }
    shapes.push_back(std::move(shape));
  }
  return shapes;
}

}  // namespace

ArmModel::~ArmModel() = default;

std::shared_ptr<const ArmModel> ArmModel::load(const ArmModelConfig& config) {
  const std::string xml = readFile(config.urdfPath, "URDF");
  const urdf::ModelInterfaceSharedPtr urdfModel = urdf::parseURDF(xml);
  if (!urdfModel) throw MotionError("cannot parse URDF '" + config.urdfPath + "'");
  const auto base = urdfModel->getLink(config.baseLink);
  const auto tip = urdfModel->getLink(config.tipLink);
  if (!base) throw MotionError("URDF '" + config.urdfPath + "' has no link '" + config.baseLink + "'");
  if (!tip) throw MotionError("URDF '" + config.urdfPath + "' has no link '" + config.tipLink + "'");

  // Joints from the tip up to the base.
  std::vector<urdf::JointConstSharedPtr> path;
  for (auto link = tip; link != base; link = link->getParent()) {
    if (!link->parent_joint || !link->getParent()) {
      throw MotionError("link '" + config.tipLink + "' is not below '" + config.baseLink + "' in '" +
                        config.urdfPath + "'");
    }
    path.push_back(link->parent_joint);
  }
  std::reverse(path.begin(), path.end());

  std::shared_ptr<ArmModel> model(new ArmModel());
  model->config_ = config;
  model->chain_ = std::make_unique<KDL::Chain>();
  std::map<std::string, int> chainFrameOfLink;  // link on the chain → index of its frame
  chainFrameOfLink[config.baseLink] = -1;
  for (const auto& joint : path) {
    const KDL::Frame origin = toKdl(toEigen(joint->parent_to_joint_origin_transform));
    const KDL::Vector axis = origin.M * KDL::Vector(joint->axis.x, joint->axis.y, joint->axis.z);
    KDL::Joint kdlJoint(joint->name, KDL::Joint::None);
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        kdlJoint = KDL::Joint(joint->name, origin.p, axis, KDL::Joint::RotAxis);
        break;
      case urdf::Joint::PRISMATIC:
        kdlJoint = KDL::Joint(joint->name, origin.p, axis, KDL::Joint::TransAxis);
        break;
      case urdf::Joint::FIXED:
        break;
      default:
        throw MotionError("joint '" + joint->name + "' on the chain has an unsupported type");
    }
    if (kdlJoint.getType() != KDL::Joint::None) {
      JointLimit limit;
      limit.name = joint->name;
      if (joint->type == urdf::Joint::CONTINUOUS || !joint->limits) {
        limit.lower = -M_PI;
        limit.upper = M_PI;
      } else {
        limit.lower = joint->limits->lower;
        limit.upper = joint->limits->upper;
      }
      limit.maxVelocity = joint->limits ? joint->limits->velocity : 0.0;
      model->limits_.push_back(limit);
    }
    model->chain_->addSegment(KDL::Segment(joint->child_link_name, kdlJoint, origin));
    chainFrameOfLink[joint->child_link_name] = static_cast<int>(model->chain_->getNrOfSegments()) - 1;
  }
  if (model->limits_.empty()) throw MotionError("the chain " + config.baseLink + " → " + config.tipLink + " has no movable joint");
  model->chain_->addSegment(KDL::Segment("tcp", KDL::Joint("tcp_fixed", KDL::Joint::None), toKdl(config.tcpOffset)));

  for (const auto& file : config.limitFiles) applyLimitFile(file, config.limitFileJointPrefix, model->limits_);
  for (JointLimit& limit : model->limits_) {
    if (limit.maxAcceleration <= 0.0) limit.maxAcceleration = config.defaultMaxAcceleration;
    if (limit.maxVelocity <= 0.0 || limit.lower > limit.upper)
      throw MotionError("joint '" + limit.name + "' has no usable velocity or position limits");
  }

  // Collision links: walk the tree below the base. On-chain links take their chain frame;
  // everything else hangs off its parent with the joint at its auxiliary position.
  std::function<void(const urdf::Link&, int, const Eigen::Isometry3d&, const std::string&)> visit;
  visit = [&](const urdf::Link& link, int frame, const Eigen::Isometry3d& offset, const std::string& parentGeom) {
    std::string nextParent = parentGeom;
    auto shapes = loadShapes(link, config);
    if (!shapes.empty()) {
      CollisionLink cl;
      cl.name = link.name;
      cl.chainFrame = frame;
      cl.offset = offset;
      cl.shapes = std::move(shapes);
      cl.parentWithGeometry = parentGeom;
      model->links_.push_back(std::move(cl));
      nextParent = link.name;
    }
    for (const auto& joint : link.child_joints) {
      const auto child = urdfModel->getLink(joint->child_link_name);
      if (!child) continue;
      const auto onChain = chainFrameOfLink.find(child->name);
      if (onChain != chainFrameOfLink.end()) {
        visit(*child, onChain->second, Eigen::Isometry3d::Identity(), nextParent);
        continue;
      }
      double q = 0.0;
      if (const auto it = config.auxiliaryJointPositions.find(joint->name); it != config.auxiliaryJointPositions.end()) {
        q = it->second;
      } else if (joint->mimic) {
        const auto master = urdfModel->getJoint(joint->mimic->joint_name);
        double mq = master && master->limits ? master->limits->upper : 0.0;
        if (const auto m = config.auxiliaryJointPositions.find(joint->mimic->joint_name); m != config.auxiliaryJointPositions.end())
          mq = m->second;
        q = joint->mimic->multiplier * mq + joint->mimic->offset;
      } else if (joint->limits && joint->type != urdf::Joint::FIXED) {
        q = joint->limits->upper;
      }
      visit(*child, frame, offset * jointTransform(*joint, q), nextParent);
    }
  };
  visit(*base, -1, Eigen::Isometry3d::Identity(), "");

  std::set<std::pair<std::string, std::string>> disabled;
  auto addPair = [&](const std::string& a, const std::string& b) {
    disabled.insert(a < b ? std::make_pair(a, b) : std::make_pair(b, a));
  };
  for (const auto& l : model->links_)
    if (!l.parentWithGeometry.empty()) addPair(l.name, l.parentWithGeometry);
  if (!config.srdfPath.empty()) {
    for (const auto& [a, b] : srdfDisabledPairs(config.srdfPath)) addPair(a, b);
    for (const auto& [stateName, joints] : srdfGroupStates(config.srdfPath)) {
      Eigen::VectorXd q(model->dof());
      bool complete = true;
      for (int i = 0; i < model->dof() && complete; ++i) {
        const auto it = joints.find(model->limits_[static_cast<std::size_t>(i)].name);
        complete = it != joints.end();
        if (complete) q[i] = it->second;
      }
      if (complete) model->named_[stateName] = q;
    }
  }
  model->disabled_.assign(disabled.begin(), disabled.end());
  return model;
}

bool ArmModel::withinLimits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof() || !q.allFinite()) return false;
  for (int i = 0; i < dof(); ++i) {
    const auto& l = limits_[static_cast<std::size_t>(i)];
    if (q[i] < l.lower - tolerance || q[i] > l.upper + tolerance) return false;
  }
  return true;
}

Eigen::VectorXd ArmModel::clampToLimits(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out = q;
  for (int i = 0; i < dof(); ++i) {
    const auto& l = limits_[static_cast<std::size_t>(i)];
    out[i] = std::clamp(q[i], l.lower, l.upper);
  }
  return out;
}

Eigen::VectorXd ArmModel::midConfiguration() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i) {
    const auto& l = limits_[static_cast<std::size_t>(i)];
    q[i] = 0.5 * (l.lower + l.upper);
  }
  return q;
}

std::vector<Eigen::Isometry3d> ArmModel::chainFrames(const Eigen::VectorXd& q) const {
  if (q.size() != dof()) throw std::invalid_argument("ArmModel: joint vector of wrong size");
  std::vector<Eigen::Isometry3d> frames;
  frames.reserve(chain_->getNrOfSegments());
  KDL::Frame f = KDL::Frame::Identity();
  int j = 0;
  for (unsigned s = 0; s < chain_->getNrOfSegments(); ++s) {
    const KDL::Segment& segment = chain_->getSegment(s);
    const bool moves = segment.getJoint().getType() != KDL::Joint::None;
    f = f * segment.pose(moves ? q[j] : 0.0);
    if (moves) ++j;
    frames.push_back(toEigen(f));
  }
  return frames;
}

Eigen::Isometry3d ArmModel::forwardKinematics(const Eigen::VectorXd& q) const {
  return chainFrames(q).back();
}

std::vector<Eigen::Isometry3d> ArmModel::collisionLinkPoses(const Eigen::VectorXd& q) const {
  const auto frames = chainFrames(q);
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(links_.size());
  for (const auto& link : links_) {
    const Eigen::Isometry3d parent =
        link.chainFrame < 0 ? Eigen::Isometry3d::Identity() : frames[static_cast<std::size_t>(link.chainFrame)];
    poses.push_back(parent * link.offset);
  }
  return poses;
}

}  // namespace pats::motion
