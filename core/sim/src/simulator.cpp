#include "pats/sim/simulator.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>
#include <sstream>

#include "offscreen_renderer.hpp"
#include "pats/sim/resource_locator.hpp"
#include "pats/sim/sim_error.hpp"

namespace pats::sim {
namespace {

constexpr int kImageWidth = 640;
constexpr int kImageHeight = 480;
constexpr const char* kCameraName = "xtion";
constexpr const char* kBaseBody = "panda_link0";
constexpr const char* kTcpSite = "tcp";
constexpr const char* kLeftPad = "left_pad";
constexpr const char* kRightPad = "right_pad";
constexpr const char* kGripperActuator = "panda_gripper";
constexpr const char* kTableGeom = kPlaceTableGeom;
constexpr std::array<const char*, 2> kFingerJoints = {"panda_finger_joint1", "panda_finger_joint2"};
// Official Franka velocity limits (rad/s), SOURCES.md of the shared robot data.
constexpr std::array<double, kArmJointCount> kArmMaxVelocity = {2.1750, 2.1750, 2.1750, 2.1750,
                                                                2.6100, 2.6100, 2.6100};
// Acceleration limits (rad/s²) of the Panda's limits file that planners use
// (robots/franka_panda/config/moveit_joint_limits.yaml, a quarter of Franka's hardware limits):
// the driver refuses what a planner bound by that file would never send.
constexpr std::array<double, kArmJointCount> kArmMaxAcceleration = {3.75, 1.875, 2.5, 3.125,
                                                                    3.75, 5.0,   5.0};
constexpr std::size_t kErrorBufferSize = 1000;
// An empty close brings the pads together; anything wider means something is between them.
constexpr double kEmptyCloseWidth = 0.004;
// Below this opening speed (m/s) the fingers count as still.
constexpr double kFingerStillSpeed = 0.005;
constexpr int kFreeSpotAttempts = 2000;
constexpr double kDepthInvalidAbove = 1.0 - 1e-7;  // raw depth of "nothing hit" is 1
constexpr int kChannels = 3;
constexpr double kQuatNormEpsilon = 1e-9;

Eigen::Isometry3d poseOf(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d rotation;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rotation(r, c) = mat[3 * r + c];
  }
  pose.linear() = rotation;
  pose.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  return pose;
}

struct ObjectInfo {
  std::string name;
  int body = -1;
  int qpos_adr = -1;
  int dof_adr = -1;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

void requireFinite(double value, const char* what) {
  if (!std::isfinite(value)) throw SimError(std::string(what) + " is not finite");
}

}  // namespace

struct Simulator::Impl {
  std::string scene_name;
  SimulatorOptions options;
  mjModel* model = nullptr;
  mjData* data = nullptr;
  mjData* render_data = nullptr;
  std::unique_ptr<OffscreenRenderer> renderer;
  mutable std::mutex mutex;  // physics state
  std::mutex render_mutex;   // renderer and render_data

  std::vector<std::string> arm_names;
  JointLimits limits;
  std::array<int, kArmJointCount> arm_qpos{};
  std::array<int, kArmJointCount> arm_dof{};
  std::array<int, kArmJointCount> arm_actuator{};
  std::array<int, 2> finger_qpos{};
  std::array<int, 2> finger_dof{};
  int gripper_actuator = -1;
  int tcp_site = -1;
  int left_pad = -1;
  int left_finger_body = -1;
  int right_finger_body = -1;
  int right_pad = -1;
  int camera = -1;
  int base_body = -1;
  int table_geom = -1;
  std::vector<ObjectInfo> objects;
  std::vector<int> geom_object;  // model geom → index into objects, or -1

  TrajectoryFollower follower;
  std::function<void(const StepSample&)> step_observer;
  double gripper_target = kGripperMaxWidth;
  double gripper_setpoint = kGripperMaxWidth;
  double gripper_speed = kGripperDefaultSpeed;
  double gripper_force = kGripperDefaultForce;
  bool gripper_grasp = false;
  std::mt19937_64 rng;

  ~Impl() {
    renderer.reset();
    if (render_data != nullptr) mj_deleteData(render_data);
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }

  int requireId(int type, const char* name, const char* what) const {
    const int id = mj_name2id(model, type, name);
    if (id < 0) throw SimError("scene " + scene_name + " lacks the " + what + " '" + name + "'");
    return id;
  }

  std::vector<double> armPositions() const {
    std::vector<double> q(kArmJointCount);
    for (std::size_t j = 0; j < kArmJointCount; ++j) q[j] = data->qpos[arm_qpos[j]];
    return q;
  }

  double gripperWidth() const { return data->qpos[finger_qpos[0]] + data->qpos[finger_qpos[1]]; }
  double gripperWidthSpeed() const { return data->qvel[finger_dof[0]] + data->qvel[finger_dof[1]]; }

  void setGripperForce(double force) {
    gripper_force = force;
    model->actuator_forcerange[2 * gripper_actuator] = -force;
    model->actuator_forcerange[2 * gripper_actuator + 1] = force;
  }

  void indexModel() {
    base_body = requireId(mjOBJ_BODY, kBaseBody, "robot base body");
    camera = requireId(mjOBJ_CAMERA, kCameraName, "camera");
    tcp_site = requireId(mjOBJ_SITE, kTcpSite, "site");
    left_pad = requireId(mjOBJ_GEOM, kLeftPad, "finger pad");
    right_pad = requireId(mjOBJ_GEOM, kRightPad, "finger pad");
    left_finger_body = model->geom_bodyid[left_pad];
    right_finger_body = model->geom_bodyid[right_pad];
    table_geom = requireId(mjOBJ_GEOM, kTableGeom, "geom");
    gripper_actuator = requireId(mjOBJ_ACTUATOR, kGripperActuator, "actuator");
    for (std::size_t j = 0; j < kArmJointCount; ++j) {
      const std::string name = "panda_joint" + std::to_string(j + 1);
      const int joint = requireId(mjOBJ_JOINT, name.c_str(), "joint");
      arm_names.push_back(name);
      arm_qpos[j] = model->jnt_qposadr[joint];
      arm_dof[j] = model->jnt_dofadr[joint];
      arm_actuator[j] = requireId(mjOBJ_ACTUATOR, name.c_str(), "actuator");
      limits.names.push_back(name);
      limits.lower.push_back(model->actuator_ctrlrange[2 * arm_actuator[j]]);
      limits.upper.push_back(model->actuator_ctrlrange[2 * arm_actuator[j] + 1]);
      limits.max_velocity.push_back(kArmMaxVelocity[j]);
      limits.max_acceleration.push_back(kArmMaxAcceleration[j]);
    }
    for (std::size_t f = 0; f < kFingerJoints.size(); ++f) {
      const int joint = requireId(mjOBJ_JOINT, kFingerJoints[f], "joint");
      finger_qpos[f] = model->jnt_qposadr[joint];
      finger_dof[f] = model->jnt_dofadr[joint];
    }
    geom_object.assign(static_cast<std::size_t>(model->ngeom), -1);
    for (int body = 0; body < model->nbody; ++body) {
      const int joint = model->body_jntadr[body];
      if (joint < 0 || model->jnt_type[joint] != mjJNT_FREE) continue;
      ObjectInfo info;
      info.name = mj_id2name(model, mjOBJ_BODY, body) ? mj_id2name(model, mjOBJ_BODY, body)
                                                      : "object" + std::to_string(objects.size());
      info.body = body;
      info.qpos_adr = model->jnt_qposadr[joint];
      info.dof_adr = model->jnt_dofadr[joint];
      info.half_extents = objectHalfExtents(body);
      for (int g = 0; g < model->ngeom; ++g) {
        if (model->geom_bodyid[g] == body) geom_object[static_cast<std::size_t>(g)] = static_cast<int>(objects.size());
      }
      objects.push_back(std::move(info));
    }
    if (objects.empty()) throw SimError("scene " + scene_name + " has no movable objects");
  }

  // Box around the object's collision geoms, in its body frame, symmetric about the origin.
  Eigen::Vector3d objectHalfExtents(int body) const {
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    for (int g = 0; g < model->ngeom; ++g) {
      if (model->geom_bodyid[g] != body) continue;
      if (model->geom_contype[g] == 0 && model->geom_conaffinity[g] == 0) continue;
      const mjtNum* size = model->geom_size + 3 * g;
      Eigen::Vector3d local;
      switch (model->geom_type[g]) {
        case mjGEOM_BOX: local = Eigen::Vector3d(size[0], size[1], size[2]); break;
        case mjGEOM_CYLINDER:
        case mjGEOM_CAPSULE: local = Eigen::Vector3d(size[0], size[0], size[1] + (model->geom_type[g] == mjGEOM_CAPSULE ? size[0] : 0.0)); break;
        default: local = Eigen::Vector3d::Constant(model->geom_rbound[g]); break;
      }
      const mjtNum* q = model->geom_quat + 4 * g;
      const Eigen::Matrix3d rotation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
      const Eigen::Vector3d extent = rotation.cwiseAbs() * local;
      const Eigen::Vector3d centre(model->geom_pos[3 * g], model->geom_pos[3 * g + 1], model->geom_pos[3 * g + 2]);
      half = half.cwiseMax(centre.cwiseAbs() + extent);
    }
    return half;
  }

  Eigen::Isometry3d worldFromBase() const {
    return poseOf(data->xpos + 3 * base_body, data->xmat + 9 * base_body);
  }

  ObjectTruth truthOf(const ObjectInfo& info) const {
    ObjectTruth truth;
    truth.name = info.name;
    truth.base_from_object =
        worldFromBase().inverse() * poseOf(data->xpos + 3 * info.body, data->xmat + 9 * info.body);
    truth.half_extents = info.half_extents;
    truth.mass_kg = model->body_mass[info.body];
    truth.upright = truth.base_from_object.linear().col(2).dot(Eigen::Vector3d::UnitZ()) >= std::cos(kUprightTolerance);
    return truth;
  }

  const ObjectInfo& findObject(std::string_view name) const {
    for (const auto& info : objects) {
      if (info.name == name) return info;
    }
    throw SimError("no object '" + std::string(name) + "' in scene " + scene_name);
  }

  // One physics step with the controllers of a real Panda: servo setpoints, gravity and
  // Coriolis compensation, velocity feed-forward that cancels the joint damping on the path.
  void controlledStep() {
    const TrajectoryFollower::Setpoint setpoint = follower.setpoint(data->time);
    for (std::size_t j = 0; j < kArmJointCount; ++j) data->ctrl[arm_actuator[j]] = setpoint.positions[j];
    const double max_delta = gripper_speed * model->opt.timestep;
    gripper_setpoint += std::clamp(gripper_target - gripper_setpoint, -max_delta, max_delta);
    data->ctrl[gripper_actuator] = gripper_setpoint;

    mj_step1(model, data);
    for (std::size_t j = 0; j < kArmJointCount; ++j) {
      const int dof = arm_dof[j];
      data->qfrc_applied[dof] = data->qfrc_bias[dof] + model->dof_damping[dof] * setpoint.velocities[j];
    }
    for (int dof : finger_dof) data->qfrc_applied[dof] = data->qfrc_bias[dof];
    mj_step2(model, data);
    if (step_observer) {
      StepSample sample;
      sample.sim_time_s = data->time;
      for (std::size_t j = 0; j < kArmJointCount; ++j) {
        sample.commanded[j] = setpoint.positions[j];
        sample.commanded_velocity[j] = setpoint.velocities[j];
        sample.measured[j] = data->qpos[arm_qpos[j]];
      }
      step_observer(sample);
    }

    if (follower.active()) follower.update(data->time, armPositions());
  }

  // The grip force (N): for each movable object the smaller of the two fingers' summed contact
  // normal forces on it, the largest over the objects. One finger pushing an object, the pads
  // touching each other or the furniture give 0.
  double gripForce() const {
    std::vector<double> left(objects.size(), 0.0);
    std::vector<double> right(objects.size(), 0.0);
    for (int c = 0; c < data->ncon; ++c) {
      const mjContact& contact = data->contact[c];
      if (contact.efc_address < 0) continue;  // excluded or beyond the margin: no force
      for (const auto& [finger, other] : {std::pair{contact.geom1, contact.geom2},
                                          std::pair{contact.geom2, contact.geom1}}) {
        const int object = geom_object[static_cast<std::size_t>(other)];
        if (object < 0) continue;
        const int body = model->geom_bodyid[finger];
        if (body != left_finger_body && body != right_finger_body) continue;
        mjtNum force[6] = {};
        mj_contactForce(model, data, c, force);
        auto& sum = body == left_finger_body ? left : right;
        sum[static_cast<std::size_t>(object)] += std::abs(force[0]);
      }
    }
    double grip = 0.0;
    for (std::size_t o = 0; o < objects.size(); ++o) {
      grip = std::max(grip, std::min(left[o], right[o]));
    }
    return grip;
  }

  // A grasp command whose fingers something between the pads holds apart: the setpoint has run
  // ahead of them, and they are wider than an empty close.
  bool graspHeldApart() const {
    const double width = gripperWidth();
    return gripper_grasp && width > kEmptyCloseWidth && gripper_setpoint < width - kEmptyCloseWidth;
  }

  void validateArmPositions(const std::vector<double>& positions) const {
    if (positions.size() != kArmJointCount) {
      throw SimError("arm positions: " + std::to_string(positions.size()) + " values for " +
                     std::to_string(kArmJointCount) + " joints");
    }
    for (std::size_t j = 0; j < kArmJointCount; ++j) {
      requireFinite(positions[j], "arm position");
      if (positions[j] < limits.lower[j] || positions[j] > limits.upper[j]) {
        std::ostringstream msg;
        msg << limits.names[j] << " = " << positions[j] << " rad outside [" << limits.lower[j] << ", "
            << limits.upper[j] << "]";
        throw SimError(msg.str());
      }
    }
  }

  void placeArm(const std::vector<double>& positions) {
    for (std::size_t j = 0; j < kArmJointCount; ++j) {
      data->qpos[arm_qpos[j]] = positions[j];
      data->qvel[arm_dof[j]] = 0.0;
    }
    follower.hold(positions, data->time, "the arm was reset");
    mj_forward(model, data);
  }

  void jitterObjects() {
    if (options.object_position_jitter_m <= 0.0 && options.object_yaw_jitter_rad <= 0.0) return;
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (const auto& info : objects) {
      mjtNum* q = data->qpos + info.qpos_adr;
      q[0] += options.object_position_jitter_m * unit(rng);
      q[1] += options.object_position_jitter_m * unit(rng);
      const double yaw = options.object_yaw_jitter_rad * unit(rng);
      const Eigen::Quaterniond turned =
          Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::Quaterniond(q[3], q[4], q[5], q[6]);
      q[3] = turned.w();
      q[4] = turned.x();
      q[5] = turned.y();
      q[6] = turned.z();
    }
  }

  CameraInfo cameraInfoOf(const mjData* state) const {
    CameraInfo info;
    const double fovy = model->cam_fovy[camera] * M_PI / 180.0;
    info.intrinsics.width = kImageWidth;
    info.intrinsics.height = kImageHeight;
    info.intrinsics.fy = 0.5 * kImageHeight / std::tan(0.5 * fovy);
    info.intrinsics.fx = info.intrinsics.fy;  // MuJoCo renders square pixels
    // GL maps the optical axis to the viewport centre, between the middle pixels.
    info.intrinsics.cx = 0.5 * (kImageWidth - 1);
    info.intrinsics.cy = 0.5 * (kImageHeight - 1);
    info.near_m = model->vis.map.znear * model->stat.extent;
    info.far_m = model->vis.map.zfar * model->stat.extent;
    // MuJoCo's camera frame has y up and looks along −z; camera_optical has y down, z forward.
    Eigen::Isometry3d world_from_camera = poseOf(state->cam_xpos + 3 * camera, state->cam_xmat + 9 * camera);
    world_from_camera.linear() = world_from_camera.linear() * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    const Eigen::Isometry3d world_from_base =
        poseOf(state->xpos + 3 * base_body, state->xmat + 9 * base_body);
    info.base_from_camera = world_from_base.inverse() * world_from_camera;
    return info;
  }

  // Copies the state to render_data under the physics lock. Caller holds render_mutex.
  double snapshotForRender() {
    std::lock_guard<std::mutex> lock(mutex);
    mju_copy(render_data->qpos, data->qpos, model->nq);
    if (model->nmocap > 0) {
      mju_copy(render_data->mocap_pos, data->mocap_pos, 3 * model->nmocap);
      mju_copy(render_data->mocap_quat, data->mocap_quat, 4 * model->nmocap);
    }
    render_data->time = data->time;
    return data->time;
  }
};

Simulator::Simulator(const std::filesystem::path& scene_file, const SimulatorOptions& options)
    : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  s.options = options;
  s.scene_name = scene_file.stem().string();
  s.rng.seed(options.seed);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(scene_file, ec)) {
    throw SimError("scene file not found: " + scene_file.string());
  }
  if (!std::isfinite(options.settle_time_s) || options.settle_time_s < 0.0 ||
      !std::isfinite(options.object_position_jitter_m) || !std::isfinite(options.object_yaw_jitter_rad)) {
    throw SimError("simulator options: settle time and jitters must be finite, settle time ≥ 0");
  }
  std::array<char, kErrorBufferSize> error{};
  s.model = mj_loadXML(scene_file.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  if (s.model == nullptr) throw SimError("cannot load " + scene_file.string() + ": " + error.data());
  s.data = mj_makeData(s.model);
  s.render_data = mj_makeData(s.model);
  if (s.data == nullptr || s.render_data == nullptr) throw SimError("MuJoCo: out of memory for " + s.scene_name);
  s.indexModel();
  const std::vector<double> initial(options.initial_arm_positions.begin(), options.initial_arm_positions.end());
  s.validateArmPositions(initial);
  s.jitterObjects();
  s.data->qpos[s.finger_qpos[0]] = 0.5 * kGripperMaxWidth;
  s.data->qpos[s.finger_qpos[1]] = 0.5 * kGripperMaxWidth;
  s.setGripperForce(kGripperDefaultForce);
  s.placeArm(initial);
  s.renderer = std::make_unique<OffscreenRenderer>(s.model, kImageWidth, kImageHeight);
  s.renderer->setShadows(options.camera_shadows);
  const auto settle_steps = static_cast<long>(std::lround(options.settle_time_s / s.model->opt.timestep));
  for (long i = 0; i < settle_steps; ++i) s.controlledStep();
}

std::unique_ptr<Simulator> Simulator::loadScene(std::string_view scene_name, const SimulatorOptions& options) {
  return std::make_unique<Simulator>(scenePath(scene_name), options);
}

Simulator::~Simulator() = default;

const std::string& Simulator::sceneName() const { return impl_->scene_name; }

double Simulator::time() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->data->time;
}

double Simulator::timestep() const { return impl_->model->opt.timestep; }

void Simulator::step(int steps) {
  if (steps < 0) throw SimError("step: negative step count");
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (int i = 0; i < steps; ++i) impl_->controlledStep();
}

void Simulator::advance(double seconds) {
  requireFinite(seconds, "advance: duration");
  if (seconds < 0.0) throw SimError("advance: negative duration");
  const auto steps = std::lround(seconds / impl_->model->opt.timestep);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (long i = 0; i < steps; ++i) impl_->controlledStep();
}

void Simulator::setStepObserver(std::function<void(const StepSample&)> observer) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->step_observer = std::move(observer);
}

const std::vector<std::string>& Simulator::armJointNames() const { return impl_->arm_names; }

const JointLimits& Simulator::armLimits() const { return impl_->limits; }

JointState Simulator::jointState() const {
  const auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  JointState state;
  state.stamp = s.data->time;
  state.names = s.arm_names;
  for (std::size_t j = 0; j < kArmJointCount; ++j) {
    state.positions.push_back(s.data->qpos[s.arm_qpos[j]]);
    state.velocities.push_back(s.data->qvel[s.arm_dof[j]]);
    state.efforts.push_back(s.data->qfrc_actuator[s.arm_dof[j]]);
  }
  for (std::size_t f = 0; f < kFingerJoints.size(); ++f) {
    state.names.emplace_back(kFingerJoints[f]);
    state.positions.push_back(s.data->qpos[s.finger_qpos[f]]);
    state.velocities.push_back(s.data->qvel[s.finger_dof[f]]);
    state.efforts.push_back(s.data->qfrc_actuator[s.finger_dof[f]]);
  }
  return state;
}

void Simulator::followTrajectory(const JointTrajectory& trajectory,
                                 std::optional<double> start_time_s) {
  if (start_time_s && !std::isfinite(*start_time_s)) {
    throw SimError("bad trajectory: its start time is not finite");
  }
  auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  const double now = s.data->time;
  if (trajectory.points.empty()) {
    s.follower.holdSetpoint(now);
    return;
  }
  const double start = start_time_s.value_or(now);
  const double junction_time = std::max(start, now);
  const auto junction = s.follower.setpoint(junction_time);
  const auto normalized = normalizeTrajectory(
      trajectory, s.limits,
      TrajectoryJunction{junction.positions, junction.velocities, junction_time - start});
  s.follower.replace(normalized, start, now, s.options.tolerances);
}

TrajectoryFollower::Setpoint Simulator::armSetpoint() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->follower.setpoint(impl_->data->time);
}

TrajectoryResult Simulator::trajectoryResult() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->follower.result();
}

void Simulator::stop() {
  auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  s.follower.stop(s.armPositions(), s.data->time);
  // A grasp keeps squeezing (a stop must not drop what the hand holds); a move stops.
  if (!s.gripper_grasp) {
    const double width = s.gripperWidth();
    s.gripper_target = width;
    s.gripper_setpoint = width;
  }
}

void Simulator::gripperMove(double width_m, double speed_mps) {
  requireFinite(width_m, "gripper width");
  requireFinite(speed_mps, "gripper speed");
  if (width_m < 0.0 || width_m > kGripperMaxWidth) throw SimError("gripper width outside [0, 0.08] m");
  if (speed_mps <= 0.0 || speed_mps > kGripperMaxSpeed) throw SimError("gripper speed outside (0, 0.2] m/s");
  auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  s.gripper_setpoint = s.gripperWidth();
  s.gripper_target = width_m;
  s.gripper_speed = speed_mps;
  s.gripper_grasp = false;
  s.setGripperForce(kGripperDefaultForce);
}

void Simulator::gripperGrasp(double force_n, double speed_mps) {
  requireFinite(force_n, "gripper force");
  requireFinite(speed_mps, "gripper speed");
  if (force_n <= 0.0 || force_n > kGripperMaxForce) throw SimError("gripper force outside (0, 140] N");
  if (speed_mps <= 0.0 || speed_mps > kGripperMaxSpeed) throw SimError("gripper speed outside (0, 0.2] m/s");
  auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  s.gripper_setpoint = s.gripperWidth();
  s.gripper_target = 0.0;
  s.gripper_speed = speed_mps;
  s.gripper_grasp = true;
  s.setGripperForce(force_n);
}

void Simulator::gripperStop() {
  auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  // A grasp whose fingers something holds apart keeps squeezing: a stop must not drop what the
  // hand holds. Free fingers stop where they are.
  if (s.graspHeldApart()) return;
  const double width = s.gripperWidth();
  s.gripper_target = width;
  s.gripper_setpoint = width;
  s.gripper_grasp = false;
}

GripperState Simulator::gripperState() const {
  const auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  GripperState state;
  state.width_m = s.gripperWidth();
  state.commanded_width_m = s.gripper_target;
  state.force_limit_n = s.gripper_force;
  const bool ramping = s.gripper_setpoint != s.gripper_target;
  const bool still = std::abs(s.gripperWidthSpeed()) < kFingerStillSpeed;
  state.moving = !still || (ramping && std::abs(state.width_m - s.gripper_target) > kEmptyCloseWidth &&
                            std::abs(state.width_m - s.gripper_setpoint) < kEmptyCloseWidth);
  state.grasping = still && s.graspHeldApart();
  state.force_n = s.gripForce();
  return state;
}

Eigen::Isometry3d Simulator::tcpPose() const {
  const auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.worldFromBase().inverse() * poseOf(s.data->site_xpos + 3 * s.tcp_site, s.data->site_xmat + 9 * s.tcp_site);
}

CameraInfo Simulator::cameraInfo() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->cameraInfoOf(impl_->data);
}

RgbdFrame Simulator::renderRgbd() {
  auto& s = *impl_;
  std::lock_guard<std::mutex> render_lock(s.render_mutex);
  RgbdFrame frame;
  frame.stamp = s.snapshotForRender();
  mj_kinematics(s.model, s.render_data);
  mj_camlight(s.model, s.render_data);
  frame.info = s.cameraInfoOf(s.render_data);
  std::vector<float> raw_depth;
  frame.color.width = kImageWidth;
  frame.color.height = kImageHeight;
  s.renderer->renderColorDepth(s.model, s.render_data, s.camera, frame.color.rgb, raw_depth);
  const auto pixels = raw_depth.size();
  frame.depth_m.resize(pixels);
  frame.cloud.resize(pixels);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < kImageHeight; ++v) {
    for (int u = 0; u < kImageWidth; ++u) {
      const auto i = static_cast<std::size_t>(v) * kImageWidth + static_cast<std::size_t>(u);
      PointXYZRGB& point = frame.cloud[i];
      point.r = frame.color.rgb[kChannels * i];
      point.g = frame.color.rgb[kChannels * i + 1];
      point.b = frame.color.rgb[kChannels * i + 2];
      if (raw_depth[i] >= kDepthInvalidAbove) {
        frame.depth_m[i] = nan;
        point.x = point.y = point.z = nan;
        continue;
      }
      const double z = linearizeDepth(raw_depth[i], frame.info.near_m, frame.info.far_m);
      const Eigen::Vector3d p = backProject(frame.info.intrinsics, u, v, z);
      frame.depth_m[i] = static_cast<float>(z);
      point.x = static_cast<float>(p.x());
      point.y = static_cast<float>(p.y());
      point.z = static_cast<float>(p.z());
    }
  }
  return frame;
}

SegmentationImage Simulator::renderSegmentation() {
  auto& s = *impl_;
  std::lock_guard<std::mutex> render_lock(s.render_mutex);
  SegmentationImage image;
  image.stamp = s.snapshotForRender();
  mj_kinematics(s.model, s.render_data);
  mj_camlight(s.model, s.render_data);
  std::vector<int> geom_ids;
  s.renderer->renderGeomIds(s.model, s.render_data, s.camera, geom_ids);
  image.width = kImageWidth;
  image.height = kImageHeight;
  for (const auto& info : s.objects) image.object_names.push_back(info.name);
  image.labels.assign(geom_ids.size(), SegmentationImage::kNoObject);
  for (std::size_t i = 0; i < geom_ids.size(); ++i) {
    const int geom = geom_ids[i];
    if (geom >= 0 && geom < s.model->ngeom) image.labels[i] = static_cast<std::int16_t>(s.geom_object[static_cast<std::size_t>(geom)]);
  }
  return image;
}

std::vector<ObjectTruth> Simulator::objects() const {
  const auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  std::vector<ObjectTruth> out;
  for (const auto& info : s.objects) out.push_back(s.truthOf(info));
  return out;
}

ObjectTruth Simulator::object(std::string_view name) const {
  const auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  return s.truthOf(s.findObject(name));
}

std::optional<std::string> Simulator::heldObject() const {
  const auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  std::vector<int> touched_left;
  std::vector<int> touched_right;
  for (int c = 0; c < s.data->ncon; ++c) {
    const mjContact& contact = s.data->contact[c];
    for (const auto& [pad, other] : {std::pair{contact.geom1, contact.geom2}, std::pair{contact.geom2, contact.geom1}}) {
      const int object = s.geom_object[static_cast<std::size_t>(other)];
      if (object < 0) continue;
      if (pad == s.left_pad) touched_left.push_back(object);
      if (pad == s.right_pad) touched_right.push_back(object);
    }
  }
  for (int object : touched_left) {
    if (std::find(touched_right.begin(), touched_right.end(), object) != touched_right.end()) {
      return s.objects[static_cast<std::size_t>(object)].name;
    }
  }
  return std::nullopt;
}

std::vector<ContactTruth> Simulator::contacts() const {
  const auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  const Eigen::Isometry3d base_from_world = s.worldFromBase().inverse();
  const auto name = [&](int type, int id) {
    const char* n = mj_id2name(s.model, type, id);
    return n != nullptr ? std::string(n) : std::string();
  };
  std::vector<ContactTruth> out;
  for (int c = 0; c < s.data->ncon; ++c) {
    const mjContact& contact = s.data->contact[c];
    if (contact.efc_address < 0) continue;  // excluded or beyond the margin: no force
    ContactTruth truth;
    truth.geom1 = name(mjOBJ_GEOM, contact.geom1);
    truth.geom2 = name(mjOBJ_GEOM, contact.geom2);
    const int body1 = s.model->geom_bodyid[contact.geom1];
    const int body2 = s.model->geom_bodyid[contact.geom2];
    truth.body1 = body1 == 0 ? "world" : name(mjOBJ_BODY, body1);
    truth.body2 = body2 == 0 ? "world" : name(mjOBJ_BODY, body2);
    truth.position_base = base_from_world * Eigen::Vector3d(contact.pos[0], contact.pos[1], contact.pos[2]);
    mjtNum force[6] = {};
    mj_contactForce(s.model, s.data, c, force);
    truth.normal_force_n = force[0];
    truth.friction_force_n = std::hypot(force[1], force[2]);
    out.push_back(std::move(truth));
  }
  return out;
}

SurfaceBox Simulator::surfaceBox(std::string_view geom_name) const {
  const auto& s = *impl_;
  const std::string name(geom_name);
  const int geom = mj_name2id(s.model, mjOBJ_GEOM, name.c_str());
  if (geom < 0 || s.model->geom_type[geom] != mjGEOM_BOX) {
    throw SimError("no box geom '" + name + "' in scene " + s.scene_name);
  }
  std::lock_guard<std::mutex> lock(s.mutex);
  SurfaceBox box;
  box.base_from_box =
      s.worldFromBase().inverse() * poseOf(s.data->geom_xpos + 3 * geom, s.data->geom_xmat + 9 * geom);
  const mjtNum* size = s.model->geom_size + 3 * geom;
  box.half_extents = Eigen::Vector3d(size[0], size[1], size[2]);
  return box;
}

double Simulator::surfaceHeight(std::string_view geom_name) const {
  const SurfaceBox box = surfaceBox(geom_name);
  return box.base_from_box.translation().z() + box.base_from_box.linear().row(2).cwiseAbs().dot(box.half_extents);
}

std::optional<Eigen::Vector3d> Simulator::freeTableSpot(double clearance_m) {
  requireFinite(clearance_m, "free spot clearance");
  if (clearance_m < 0.0) throw SimError("free spot clearance is negative");
  auto& s = *impl_;
  std::lock_guard<std::mutex> lock(s.mutex);
  const Eigen::Isometry3d base_from_world = s.worldFromBase().inverse();
  const Eigen::Isometry3d base_from_table =
      base_from_world * poseOf(s.data->geom_xpos + 3 * s.table_geom, s.data->geom_xmat + 9 * s.table_geom);
  const mjtNum* size = s.model->geom_size + 3 * s.table_geom;
  const double reach_x = size[0] - clearance_m;
  const double reach_y = size[1] - clearance_m;
  if (reach_x <= 0.0 || reach_y <= 0.0) return std::nullopt;
  std::vector<std::pair<Eigen::Vector2d, double>> footprints;
  for (const auto& info : s.objects) {
    const auto truth = s.truthOf(info);
    footprints.emplace_back(truth.base_from_object.translation().head<2>(), info.half_extents.head<2>().norm());
  }
  std::uniform_real_distribution<double> along_x(-reach_x, reach_x);
  std::uniform_real_distribution<double> along_y(-reach_y, reach_y);
  for (int attempt = 0; attempt < kFreeSpotAttempts; ++attempt) {
    const Eigen::Vector3d spot = base_from_table * Eigen::Vector3d(along_x(s.rng), along_y(s.rng), size[2]);
    bool free = true;
    for (const auto& [centre, radius] : footprints) {
      if ((spot.head<2>() - centre).norm() < radius + clearance_m) {
        free = false;
        break;
      }
    }
    if (free) return spot;
  }
  return std::nullopt;
}

void Simulator::setObjectPose(std::string_view name, const Eigen::Isometry3d& base_from_object) {
  auto& s = *impl_;
  if (!base_from_object.matrix().allFinite()) throw SimError("object pose is not finite");
  std::lock_guard<std::mutex> lock(s.mutex);
  const auto& info = s.findObject(name);
  const Eigen::Isometry3d world_from_object = s.worldFromBase() * base_from_object;
  Eigen::Quaterniond q(world_from_object.linear());
  if (q.norm() < kQuatNormEpsilon) throw SimError("object pose has no valid rotation");
  q.normalize();
  mjtNum* qpos = s.data->qpos + info.qpos_adr;
  for (int i = 0; i < 3; ++i) qpos[i] = world_from_object.translation()[i];
  qpos[3] = q.w();
  qpos[4] = q.x();
  qpos[5] = q.y();
  qpos[6] = q.z();
  for (int i = 0; i < 6; ++i) s.data->qvel[info.dof_adr + i] = 0.0;
  mj_forward(s.model, s.data);
}

void Simulator::resetArm(const std::vector<double>& positions) {
  auto& s = *impl_;
  s.validateArmPositions(positions);
  std::lock_guard<std::mutex> lock(s.mutex);
  s.placeArm(positions);
}

const char* toString(TrajectoryStatus status) {
  switch (status) {
    case TrajectoryStatus::kIdle: return "idle";
    case TrajectoryStatus::kExecuting: return "executing";
    case TrajectoryStatus::kSucceeded: return "succeeded";
    case TrajectoryStatus::kAborted: return "aborted";
    case TrajectoryStatus::kStopped: return "stopped";
  }
  return "unknown";
}

}  // namespace pats::sim
