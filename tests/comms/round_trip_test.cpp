// Every message type crosses real Cyclone DDS (in one process) unchanged, under the ROS 2 DDS
// type name and an rt/ topic name.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <cstring>
#include <string>
#include <vector>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/dds_error.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"

namespace pats::comms {
namespace {

constexpr dds_domainid_t kDomain = 40;

class RoundTripTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { useLoopbackConfigUnlessUserSet(); }
  RoundTripTest() : participant_(kDomain) {}

  template <class T>
  Message<T> roundTrip(const std::string& ros_name, const T& sample) {
    const std::string topic = ddsTopicName(ros_name);
    Reader<T> reader(participant_, topic, reliableQos());
    Writer<T> writer(participant_, topic, reliableQos());
    EXPECT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
    EXPECT_EQ(writer.topic().name(), "rt" + ros_name);
    char name[256] = {};
    EXPECT_GT(dds_get_name(writer.topic().handle(), name, sizeof name), 0);
    EXPECT_EQ(std::string(name), "rt" + ros_name);
    writer.write(sample);
    auto got = reader.take(std::chrono::seconds(10));
    if (!got) {
      ADD_FAILURE() << "no sample on " << topic;
      return Message<T>();
    }
    return std::move(*got);
  }

  Participant participant_;
};

// Station ids with every byte distinct and the top bit set: a field cut to 32 bits, shifted by
// a misaligned offset or swapped with its neighbour reads back differently.
constexpr std::uint64_t kStation = 0xf1e2d3c4b5a69788ULL;
constexpr std::uint64_t kOtherStation = 0x8877665544332211ULL;

void fillHeader(msg::Header& h, std::int32_t sec, const char* frame) {
  h.stamp_.sec_ = sec;
  h.stamp_.nanosec_ = 123456789u;
  assignString(h.frame_id_, frame);
}
void expectHeader(const msg::Header& a, const msg::Header& b) {
  EXPECT_EQ(a.stamp_.sec_, b.stamp_.sec_);
  EXPECT_EQ(a.stamp_.nanosec_, b.stamp_.nanosec_);
  EXPECT_EQ(viewString(a.frame_id_), viewString(b.frame_id_));
}
template <class Seq>
void expectSeq(const Seq& a, const Seq& b) {
  const auto x = viewSequence(a);
  const auto y = viewSequence(b);
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_EQ(x[i], y[i]) << "element " << i;
}
void fillImage(msg::Image& im, const char* enc, std::uint32_t w, std::uint32_t h,
               std::uint32_t bpp) {
  fillHeader(im.header_, 17, "camera_color_optical_frame");
  im.width_ = w;
  im.height_ = h;
  im.step_ = w * bpp;
  assignString(im.encoding_, enc);
  resizeSequence(im.data_, static_cast<std::size_t>(w) * h * bpp);
  for (std::uint32_t i = 0; i < im.data_._length; ++i) {
    im.data_._buffer[i] = static_cast<std::uint8_t>(i * 7 + 3);
  }
}
void expectImage(const msg::Image& a, const msg::Image& b) {
  expectHeader(a.header_, b.header_);
  EXPECT_EQ(a.width_, b.width_);
  EXPECT_EQ(a.height_, b.height_);
  EXPECT_EQ(a.step_, b.step_);
  EXPECT_EQ(a.is_bigendian_, b.is_bigendian_);
  EXPECT_EQ(viewString(a.encoding_), viewString(b.encoding_));
  expectSeq(a.data_, b.data_);
}
void fillTrajectory(msg::JointTrajectory& t) {
  fillHeader(t.header_, 5, "base");
  const std::vector<std::string> names{"joint1", "joint2", "joint3"};
  assignStrings(t.joint_names_, names);
  allocateStructSequence(t.points_, 2);
  for (std::uint32_t i = 0; i < 2; ++i) {
    auto& p = t.points_._buffer[i];
    const std::vector<double> q{0.1 * i, 0.2, -0.3};
    assignSequence(p.positions_, std::span<const double>(q));
    assignSequence(p.velocities_, std::span<const double>(q));
    const std::vector<double> acc{1.5};
    assignSequence(p.accelerations_, std::span<const double>(acc));
    p.time_from_start_ = msg::Duration{static_cast<std::int32_t>(i), 500000000u};
  }
}
void expectTrajectory(const msg::JointTrajectory& a, const msg::JointTrajectory& b) {
  expectHeader(a.header_, b.header_);
  EXPECT_EQ(viewStrings(a.joint_names_), viewStrings(b.joint_names_));
  ASSERT_EQ(a.points_._length, b.points_._length);
  for (std::uint32_t i = 0; i < a.points_._length; ++i) {
    expectSeq(a.points_._buffer[i].positions_, b.points_._buffer[i].positions_);
    expectSeq(a.points_._buffer[i].velocities_, b.points_._buffer[i].velocities_);
    expectSeq(a.points_._buffer[i].accelerations_, b.points_._buffer[i].accelerations_);
    expectSeq(a.points_._buffer[i].effort_, b.points_._buffer[i].effort_);
    EXPECT_EQ(a.points_._buffer[i].time_from_start_.sec_, b.points_._buffer[i].time_from_start_.sec_);
    EXPECT_EQ(a.points_._buffer[i].time_from_start_.nanosec_,
              b.points_._buffer[i].time_from_start_.nanosec_);
  }
}
void fillPose(msg::Pose& p) {
  p.position_ = {0.5, -0.25, 1.125};
  p.orientation_ = {0.0, 0.0, std::sqrt(0.5), std::sqrt(0.5)};
}
void expectPose(const msg::Pose& a, const msg::Pose& b) {
  EXPECT_EQ(a.position_.x_, b.position_.x_);
  EXPECT_EQ(a.position_.y_, b.position_.y_);
  EXPECT_EQ(a.position_.z_, b.position_.z_);
  EXPECT_EQ(a.orientation_.x_, b.orientation_.x_);
  EXPECT_EQ(a.orientation_.y_, b.orientation_.y_);
  EXPECT_EQ(a.orientation_.z_, b.orientation_.z_);
  EXPECT_EQ(a.orientation_.w_, b.orientation_.w_);
}

TEST_F(RoundTripTest, TypeNamesAreRosDdsNames) {
  EXPECT_EQ(Topic<msg::Image>(participant_, "rt/a").typeName(), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(Topic<msg::CameraInfo>(participant_, "rt/b").typeName(),
            "sensor_msgs::msg::dds_::CameraInfo_");
  EXPECT_EQ(Topic<msg::PointCloud2>(participant_, "rt/c").typeName(),
            "sensor_msgs::msg::dds_::PointCloud2_");
  EXPECT_EQ(Topic<msg::JointState>(participant_, "rt/d").typeName(),
            "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(Topic<msg::PoseStamped>(participant_, "rt/e").typeName(),
            "geometry_msgs::msg::dds_::PoseStamped_");
  EXPECT_EQ(Topic<msg::JointTrajectory>(participant_, "rt/f").typeName(),
            "trajectory_msgs::msg::dds_::JointTrajectory_");
  EXPECT_EQ(Topic<msg::Time>(participant_, "rt/g").typeName(),
            "builtin_interfaces::msg::dds_::Time_");
  EXPECT_EQ(Topic<msg::Header>(participant_, "rt/h").typeName(), "std_msgs::msg::dds_::Header_");
  EXPECT_EQ(Topic<msg::GraspRequest>(participant_, "rt/i").typeName(),
            "pats_msgs::msg::dds_::GraspRequest_");
  EXPECT_EQ(Topic<msg::ExecutorStatus>(participant_, "rt/j").typeName(),
            "pats_msgs::msg::dds_::ExecutorStatus_");
  EXPECT_EQ(Topic<msg::StationHeartbeat>(participant_, "rt/k").typeName(),
            "pats_msgs::msg::dds_::StationHeartbeat_");
  EXPECT_EQ(Topic<msg::DriverStatus>(participant_, "rt/l").typeName(),
            "pats_msgs::msg::dds_::DriverStatus_");
  EXPECT_EQ(MessageTraits<msg::StationHeartbeat>::rosType(), "pats_msgs/msg/StationHeartbeat");
  EXPECT_EQ(MessageTraits<msg::DriverStatus>::rosType(), "pats_msgs/msg/DriverStatus");
  EXPECT_EQ(MessageTraits<msg::Plan>::rosType(), "pats_msgs/msg/Plan");
}

TEST_F(RoundTripTest, BuiltinAndStdTypes) {
  msg::Time t{-3, 999999999u};
  auto t2 = roundTrip<msg::Time>("/test/time", t);
  EXPECT_EQ(t2->sec_, -3);
  EXPECT_EQ(t2->nanosec_, 999999999u);
  msg::Duration d{42, 7u};
  auto d2 = roundTrip<msg::Duration>("/test/duration", d);
  EXPECT_EQ(d2->sec_, 42);
  EXPECT_EQ(d2->nanosec_, 7u);
  Message<msg::Header> h;
  fillHeader(*h, 99, "base");
  expectHeader(*roundTrip<msg::Header>("/test/header", *h), *h);
}

TEST_F(RoundTripTest, SensorTypes) {
  Message<msg::Image> im;
  fillImage(*im, "rgb8", 5, 3, 3);
  expectImage(*roundTrip<msg::Image>("/camera/color/image_raw", *im), *im);

  Message<msg::RegionOfInterest> roi;
  *roi = msg::RegionOfInterest{1, 2, 3, 4, true};
  auto roi2 = roundTrip<msg::RegionOfInterest>("/test/roi", *roi);
  EXPECT_EQ(roi2->x_offset_, 1u);
  EXPECT_EQ(roi2->width_, 4u);
  EXPECT_TRUE(roi2->do_rectify_);

  Message<msg::CameraInfo> ci;
  fillHeader(ci->header_, 3, "camera_color_optical_frame");
  ci->width_ = 640;
  ci->height_ = 480;
  assignString(ci->distortion_model_, "plumb_bob");
  const std::vector<double> dist{0.1, -0.2, 0.001, 0.002, 0.05};
  assignSequence(ci->d_, std::span<const double>(dist));
  for (int i = 0; i < 9; ++i) ci->k_[i] = ci->r_[i] = 1.0 + i;
  for (int i = 0; i < 12; ++i) ci->p_[i] = 0.5 * i;
  ci->binning_x_ = 2;
  ci->binning_y_ = 3;
  ci->roi_ = msg::RegionOfInterest{10, 20, 30, 40, false};
  auto ci2 = roundTrip<msg::CameraInfo>("/camera/color/camera_info", *ci);
  expectHeader(ci2->header_, ci->header_);
  EXPECT_EQ(ci2->width_, 640u);
  EXPECT_EQ(viewString(ci2->distortion_model_), "plumb_bob");
  expectSeq(ci2->d_, ci->d_);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(ci2->k_[i], ci->k_[i]);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(ci2->p_[i], ci->p_[i]);
  EXPECT_EQ(ci2->binning_y_, 3u);
  EXPECT_EQ(ci2->roi_.height_, 30u);

  Message<msg::PointField> pf;
  assignString(pf->name_, "rgb");
  pf->offset_ = 16;
  pf->datatype_ = sensor_msgs_msg_dds__PointField_Constants_FLOAT32_;
  pf->count_ = 1;
  auto pf2 = roundTrip<msg::PointField>("/test/point_field", *pf);
  EXPECT_EQ(viewString(pf2->name_), "rgb");
  EXPECT_EQ(pf2->offset_, 16u);
  EXPECT_EQ(pf2->datatype_, 7);

  Message<msg::PointCloud2> pc;
  fillHeader(pc->header_, 8, "camera_depth_optical_frame");
  pc->width_ = 4;
  pc->height_ = 2;
  allocateStructSequence(pc->fields_, 2);
  assignString(pc->fields_._buffer[0].name_, "x");
  pc->fields_._buffer[0].datatype_ = 7;
  pc->fields_._buffer[0].count_ = 1;
  assignString(pc->fields_._buffer[1].name_, "y");
  pc->fields_._buffer[1].offset_ = 4;
  pc->fields_._buffer[1].datatype_ = 7;
  pc->fields_._buffer[1].count_ = 1;
  pc->point_step_ = 8;
  pc->row_step_ = 32;
  resizeSequence(pc->data_, 64);
  for (std::uint32_t i = 0; i < 64; ++i) pc->data_._buffer[i] = static_cast<std::uint8_t>(255 - i);
  pc->is_dense_ = true;
  auto pc2 = roundTrip<msg::PointCloud2>("/camera/depth/points", *pc);
  expectHeader(pc2->header_, pc->header_);
  EXPECT_EQ(pc2->width_, 4u);
  EXPECT_EQ(pc2->height_, 2u);
  ASSERT_EQ(pc2->fields_._length, 2u);
  EXPECT_EQ(viewString(pc2->fields_._buffer[1].name_), "y");
  EXPECT_EQ(pc2->fields_._buffer[1].offset_, 4u);
  EXPECT_EQ(pc2->point_step_, 8u);
  EXPECT_EQ(pc2->row_step_, 32u);
  EXPECT_TRUE(pc2->is_dense_);
  EXPECT_FALSE(pc2->is_bigendian_);
  expectSeq(pc2->data_, pc->data_);

  Message<msg::JointState> js;
  fillHeader(js->header_, 9, "");
  const std::vector<std::string> names{"panda_joint1", "panda_joint2"};
  assignStrings(js->name_, names);
  const std::vector<double> q{0.25, -1.5};
  assignSequence(js->position_, std::span<const double>(q));
  assignSequence(js->effort_, std::span<const double>(q));
  auto js2 = roundTrip<msg::JointState>("/joint_states", *js);
  EXPECT_EQ(viewStrings(js2->name_), names);
  expectSeq(js2->position_, js->position_);
  expectSeq(js2->velocity_, js->velocity_);
  expectSeq(js2->effort_, js->effort_);
}

TEST_F(RoundTripTest, GeometryAndTrajectoryTypes) {
  msg::Point p{1, 2, 3};
  EXPECT_EQ(roundTrip<msg::Point>("/test/point", p)->z_, 3.0);
  msg::Vector3 v{4, 5, 6};
  EXPECT_EQ(roundTrip<msg::Vector3>("/test/vector3", v)->y_, 5.0);
  msg::Quaternion q{0.1, 0.2, 0.3, 0.9};
  EXPECT_EQ(roundTrip<msg::Quaternion>("/test/quaternion", q)->w_, 0.9);
  msg::Pose pose{};
  fillPose(pose);
  expectPose(*roundTrip<msg::Pose>("/test/pose", pose), pose);
  Message<msg::PoseStamped> ps;
  fillHeader(ps->header_, 11, "base");
  fillPose(ps->pose_);
  auto ps2 = roundTrip<msg::PoseStamped>("/grasp/target_pose", *ps);
  expectHeader(ps2->header_, ps->header_);
  expectPose(ps2->pose_, ps->pose_);

  Message<msg::JointTrajectoryPoint> pt;
  const std::vector<double> x{1, 2};
  assignSequence(pt->positions_, std::span<const double>(x));
  pt->time_from_start_ = msg::Duration{1, 2};
  auto pt2 = roundTrip<msg::JointTrajectoryPoint>("/test/point_traj", *pt);
  expectSeq(pt2->positions_, pt->positions_);
  EXPECT_EQ(pt2->time_from_start_.nanosec_, 2u);
  Message<msg::JointTrajectory> t;
  fillTrajectory(*t);
  expectTrajectory(*roundTrip<msg::JointTrajectory>("/arm/joint_trajectory", *t), *t);
}

TEST_F(RoundTripTest, PatsTypes) {
  Message<msg::GraspRequest> g;
  fillHeader(g->header_, 20, "camera_color_optical_frame");
  g->station_id_ = kStation;
  assignString(g->request_id_, "grasp-1");
  g->time_to_live_ = msg::Duration{-2, 5};
  g->snapshot_stamp_ = msg::Time{19, 6};
  g->pixel_u_ = 320;
  g->pixel_v_ = 240;
  fillImage(g->mask_, "mono8", 6, 4, 1);
  auto g2 = roundTrip<msg::GraspRequest>("/pats/grasp_request", *g);
  expectHeader(g2->header_, g->header_);
  EXPECT_EQ(g2->station_id_, kStation);
  EXPECT_EQ(viewString(g2->request_id_), "grasp-1");
  EXPECT_EQ(g2->time_to_live_.sec_, -2);
  EXPECT_EQ(g2->time_to_live_.nanosec_, 5u);
  EXPECT_EQ(g2->snapshot_stamp_.sec_, 19);
  EXPECT_EQ(g2->pixel_u_, 320u);
  EXPECT_EQ(g2->pixel_v_, 240u);
  expectImage(g2->mask_, g->mask_);

  Message<msg::PlaceRequest> pr;
  fillHeader(pr->header_, 30, "camera_color_optical_frame");
  pr->station_id_ = kOtherStation;
  assignString(pr->request_id_, "place-1");
  assignString(pr->grasp_request_id_, "grasp-1");
  pr->time_to_live_ = msg::Duration{31, 999999999u};
  pr->snapshot_stamp_ = msg::Time{29, 1};
  pr->pixel_u_ = 10;
  pr->pixel_v_ = 11;
  auto pr2 = roundTrip<msg::PlaceRequest>("/pats/place_request", *pr);
  expectHeader(pr2->header_, pr->header_);
  EXPECT_EQ(pr2->station_id_, kOtherStation);
  EXPECT_EQ(viewString(pr2->request_id_), "place-1");
  EXPECT_EQ(viewString(pr2->grasp_request_id_), "grasp-1");
  EXPECT_EQ(pr2->time_to_live_.sec_, 31);
  EXPECT_EQ(pr2->time_to_live_.nanosec_, 999999999u);
  EXPECT_EQ(pr2->snapshot_stamp_.sec_, 29);
  EXPECT_EQ(pr2->snapshot_stamp_.nanosec_, 1u);
  EXPECT_EQ(pr2->pixel_v_, 11u);

  Message<msg::Plan> plan;
  fillHeader(plan->header_, 40, "base");
  plan->station_id_ = kStation;
  assignString(plan->request_id_, "grasp-1");
  plan->kind_ = pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_;
  plan->accepted_ = true;
  plan->reject_code_ = pats_msgs_msg_dds__Plan_Constants_REJECT_HAND_EMPTY_;  // any octet crosses
  assignString(plan->reason_, "why not");
  plan->confirm_within_ = msg::Duration{15, 250000000u};
  fillPose(plan->pose_);
  plan->approach_type_ = pats_msgs_msg_dds__Plan_Constants_APPROACH_SIDE_;
  plan->width_ = 0.042;
  plan->approach_ = msg::Vector3{0, 0, -1};
  plan->approach_distance_ = 0.1;
  fillTrajectory(plan->trajectory_);
  auto plan2 = roundTrip<msg::Plan>("/pats/plan", *plan);
  expectHeader(plan2->header_, plan->header_);
  EXPECT_EQ(plan2->station_id_, kStation);
  EXPECT_EQ(viewString(plan2->request_id_), "grasp-1");
  EXPECT_EQ(plan2->kind_, pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_);
  EXPECT_TRUE(plan2->accepted_);
  EXPECT_EQ(plan2->reject_code_, 13);
  EXPECT_EQ(viewString(plan2->reason_), "why not");
  EXPECT_EQ(plan2->approach_type_, 1);
  EXPECT_EQ(plan2->width_, 0.042);
  EXPECT_EQ(plan2->approach_.z_, -1.0);
  EXPECT_EQ(plan2->approach_distance_, 0.1);
  EXPECT_EQ(plan2->confirm_within_.sec_, 15);
  EXPECT_EQ(plan2->confirm_within_.nanosec_, 250000000u);
  expectPose(plan2->pose_, plan->pose_);
  expectTrajectory(plan2->trajectory_, plan->trajectory_);

  Message<msg::Command> c;
  fillHeader(c->header_, 50, "");
  c->station_id_ = kStation;
  c->command_id_ = kOtherStation;  // any 64-bit value
  assignString(c->request_id_, "grasp-1");
  c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_RESUME_;
  c->time_to_live_ = msg::Duration{51, 7u};
  auto c2 = roundTrip<msg::Command>("/pats/command", *c);
  expectHeader(c2->header_, c->header_);
  EXPECT_EQ(c2->station_id_, kStation);
  EXPECT_EQ(c2->command_id_, kOtherStation);
  EXPECT_EQ(c2->action_, 3);
  EXPECT_EQ(viewString(c2->request_id_), "grasp-1");
  EXPECT_EQ(c2->time_to_live_.sec_, 51);
  EXPECT_EQ(c2->time_to_live_.nanosec_, 7u);

  Message<msg::ExecutorStatus> s;
  fillHeader(s->header_, 60, "");
  s->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_EXECUTING_;
  assignString(s->phase_, "approach");
  s->progress_ = 0.75f;
  s->owner_station_id_ = kStation;
  assignString(s->current_request_id_, "grasp-1");
  s->holding_ = true;
  s->last_station_id_ = kOtherStation;
  s->last_result_ = pats_msgs_msg_dds__ExecutorStatus_Constants_RESULT_SUCCEEDED_;
  assignString(s->last_request_id_, "grasp-0");
  s->latch_ = pats_msgs_msg_dds__ExecutorStatus_Constants_LATCH_STATION_LOST_;
  s->latch_station_id_ = 0x0102030405060708ULL;
  s->latch_command_id_ = 0xa1b2c3d4e5f60718ULL;
  s->queue_length_ = 0xfeedbeefu;
  assignString(s->message_, "moving");
  auto s2 = roundTrip<msg::ExecutorStatus>("/pats/status", *s);
  expectHeader(s2->header_, s->header_);
  EXPECT_EQ(s2->state_, 3);
  EXPECT_EQ(viewString(s2->phase_), "approach");
  EXPECT_EQ(s2->progress_, 0.75f);
  EXPECT_EQ(s2->owner_station_id_, kStation);
  EXPECT_EQ(viewString(s2->current_request_id_), "grasp-1");
  EXPECT_TRUE(s2->holding_);
  EXPECT_EQ(s2->last_station_id_, kOtherStation);
  EXPECT_EQ(s2->last_result_, 1);
  EXPECT_EQ(viewString(s2->last_request_id_), "grasp-0");
  EXPECT_EQ(s2->latch_, 2);
  EXPECT_EQ(s2->latch_station_id_, 0x0102030405060708ULL);
  EXPECT_EQ(s2->latch_command_id_, 0xa1b2c3d4e5f60718ULL);
  EXPECT_EQ(s2->queue_length_, 0xfeedbeefu);
  EXPECT_EQ(viewString(s2->message_), "moving");

  Message<msg::GripperCommand> gc;
  fillHeader(gc->header_, 70, "");
  assignString(gc->request_id_, "grip-1");
  gc->expiry_ = msg::Time{71, 0};
  gc->mode_ = pats_msgs_msg_dds__GripperCommand_Constants_MODE_GRASP_;
  gc->width_ = 0.01;
  gc->speed_ = 0.05;
  gc->force_ = 20.0;
  auto gc2 = roundTrip<msg::GripperCommand>("/gripper/command", *gc);
  EXPECT_EQ(viewString(gc2->request_id_), "grip-1");
  EXPECT_EQ(gc2->expiry_.sec_, 71);
  EXPECT_EQ(gc2->mode_, 1);
  EXPECT_EQ(gc2->width_, 0.01);
  EXPECT_EQ(gc2->speed_, 0.05);
  EXPECT_EQ(gc2->force_, 20.0);

  Message<msg::GripperState> gs;
  fillHeader(gs->header_, 80, "");
  gs->width_ = 0.031;
  gs->moving_ = false;
  gs->grasped_ = true;
  gs->force_ = -12.625;  // a sign and a fraction that a float would still hold exactly
  assignString(gs->last_request_id_, "grip-1");
  gs->last_result_ = pats_msgs_msg_dds__GripperState_Constants_RESULT_SUCCEEDED_;
  auto gs2 = roundTrip<msg::GripperState>("/gripper/state", *gs);
  EXPECT_EQ(gs2->width_, 0.031);
  EXPECT_FALSE(gs2->moving_);
  EXPECT_TRUE(gs2->grasped_);
  EXPECT_EQ(gs2->force_, -12.625);
  EXPECT_EQ(viewString(gs2->last_request_id_), "grip-1");
  EXPECT_EQ(gs2->last_result_, 1);
  gs->force_ = 1.0 + 0x1p-40;  // needs a double: a float field would round it to 1
  EXPECT_EQ(roundTrip<msg::GripperState>("/gripper/state_fine", *gs)->force_, 1.0 + 0x1p-40);

  Message<msg::StationHeartbeat> hb;
  fillHeader(hb->header_, 90, "");
  hb->station_id_ = kStation;
  hb->sequence_ = 0x7fffffffffffffffULL + 2;
  assignString(hb->station_name_, "bench-3:31337");
  auto hb2 = roundTrip<msg::StationHeartbeat>("/pats/heartbeat", *hb);
  expectHeader(hb2->header_, hb->header_);
  EXPECT_EQ(hb2->station_id_, kStation);
  EXPECT_EQ(hb2->sequence_, 0x8000000000000001ULL);
  EXPECT_EQ(viewString(hb2->station_name_), "bench-3:31337");

  Message<msg::DriverStatus> ds;
  fillHeader(ds->header_, 100, "");
  ds->trajectory_stamp_ = msg::Time{99, 424242u};
  ds->trajectory_accepted_ = false;
  assignString(ds->reason_, "joint 4 velocity 2.9 rad/s above its limit 2.61 rad/s");
  ds->executing_ = true;
  assignString(ds->fault_, "encoder 3");
  auto ds2 = roundTrip<msg::DriverStatus>("/pats_driver/status", *ds);
  expectHeader(ds2->header_, ds->header_);
  EXPECT_EQ(ds2->trajectory_stamp_.sec_, 99);
  EXPECT_EQ(ds2->trajectory_stamp_.nanosec_, 424242u);
  EXPECT_FALSE(ds2->trajectory_accepted_);
  EXPECT_EQ(viewString(ds2->reason_), "joint 4 velocity 2.9 rad/s above its limit 2.61 rad/s");
  EXPECT_TRUE(ds2->executing_);
  EXPECT_EQ(viewString(ds2->fault_), "encoder 3");
  // The opposite booleans cross too (a field stuck at one value would pass the case above).
  ds->trajectory_accepted_ = true;
  ds->executing_ = false;
  assignString(ds->fault_, "");
  auto ds3 = roundTrip<msg::DriverStatus>("/pats_driver/status2", *ds);
  EXPECT_TRUE(ds3->trajectory_accepted_);
  EXPECT_FALSE(ds3->executing_);
  EXPECT_TRUE(viewString(ds3->fault_).empty());
}

TEST_F(RoundTripTest, CallbackReaderReceivesEverySampleInOrder) {
  const std::string topic = ddsTopicName("/test/callback");
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<std::string> got;
  std::thread::id callback_thread;
  Reader<msg::ExecutorStatus> reader(
      participant_, topic, commandQos(),
      [&](const msg::ExecutorStatus& s, const SampleMeta&) {
        std::lock_guard lock(mutex);
        got.emplace_back(viewString(s.message_));
        callback_thread = std::this_thread::get_id();
        cv.notify_all();
      });
  Writer<msg::ExecutorStatus> writer(participant_, topic, commandQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
  constexpr int kCount = 50;
  for (int i = 0; i < kCount; ++i) {
    Message<msg::ExecutorStatus> s;
    assignString(s->message_, std::to_string(i));
    writer.write(*s);
  }
  std::unique_lock lock(mutex);
  ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(10), [&] { return got.size() == kCount; }));
  for (int i = 0; i < kCount; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], std::to_string(i));
  // Cyclone delivers a local writer's samples synchronously: in one process the callback runs
  // on the writing thread (reader.hpp documents this; remote samples use the receive thread).
  EXPECT_EQ(callback_thread, std::this_thread::get_id());
  EXPECT_EQ(reader.callbackErrors(), 0u);
}

TEST_F(RoundTripTest, ThrowingCallbackIsCountedNotPropagated) {
  const std::string topic = ddsTopicName("/test/throwing_callback");
  std::atomic<int> calls{0};
  Reader<msg::Command> reader(participant_, topic, commandQos(),
                              [&](const msg::Command&, const SampleMeta&) {
                                ++calls;
                                throw std::runtime_error("consumer failed");
                              });
  Writer<msg::Command> writer(participant_, topic, commandQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
  Message<msg::Command> c;
  writer.write(*c);
  writer.write(*c);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (reader.callbackErrors() < 2 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_EQ(calls.load(), 2);
  EXPECT_EQ(reader.callbackErrors(), 2u);
}

TEST_F(RoundTripTest, TakeTimesOutWithoutData) {
  Reader<msg::Command> reader(participant_, ddsTopicName("/test/silent"), commandQos());
  EXPECT_FALSE(reader.take(std::chrono::milliseconds(50)).has_value());
}

TEST_F(RoundTripTest, DdsErrorsCarryTheReturnCodeText) {
  try {
    Topic<msg::Image> bad(participant_, "rt/bad topic name with spaces*");
    FAIL() << "invalid topic name accepted";
  } catch (const DdsError& e) {
    EXPECT_LT(e.code(), 0);
    EXPECT_NE(std::string(e.what()).find("dds_create_topic"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(dds_strretcode(e.code())), std::string::npos);
  }
}

}  // namespace
}  // namespace pats::comms
