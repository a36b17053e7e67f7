// The bytes Cyclone produces for a small Image and a StationHeartbeat equal a CDR buffer
// computed by hand from the rules in ros2_msgs/NOTES.md (classic little-endian CDR,
// encapsulation header 00 01 00 00; 8-byte fields aligned to 8 from the end of that header).
#include <gtest/gtest.h>

#include <dds/ddsi/ddsi_serdata.h>

#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/writer.hpp"

namespace pats::comms {
namespace {

constexpr dds_domainid_t kDomain = 41;

void putU32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void putString(std::vector<std::uint8_t>& b, const char* s) {
  const std::uint32_t n = static_cast<std::uint32_t>(std::strlen(s)) + 1;  // length counts NUL
  putU32(b, n);
  for (std::uint32_t i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(s[i]));
}
void putU64(std::vector<std::uint8_t>& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void padTo(std::vector<std::uint8_t>& b, std::size_t alignment) {
  // Alignment counts from the end of the 4-byte encapsulation header.
  while ((b.size() - 4) % alignment != 0) b.push_back(0);
}
void padTo4(std::vector<std::uint8_t>& b) { padTo(b, 4); }

/// The serialized form of the one sample a reader holds, waiting up to 10 s for it.
std::vector<std::uint8_t> takeSerialized(dds_entity_t reader) {
  struct ddsi_serdata* serdata = nullptr;
  dds_sample_info_t info{};
  dds_return_t n = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((n = dds_takecdr(reader, &serdata, 1, &info, DDS_ANY_STATE)) == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (n != 1) {
    ADD_FAILURE() << "no serialized sample";
    return {};
  }
  const std::uint32_t size = ddsi_serdata_size(serdata);
  std::vector<std::uint8_t> bytes(size);
  ddsi_serdata_to_ser(serdata, 0, size, bytes.data());
  ddsi_serdata_unref(serdata);
  return bytes;
}

TEST(CdrTest, SmallImageMatchesHandComputedBuffer) {
  useLoopbackConfigUnlessUserSet();
  Participant participant(kDomain);
  Reader<msg::Image> reader(participant, "rt/camera/color/image_raw", reliableQos());
  Writer<msg::Image> writer(participant, "rt/camera/color/image_raw", reliableQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));

  Message<msg::Image> image;
  image->header_.stamp_ = msg::Time{1, 2};
  assignString(image->header_.frame_id_, "cam");
  image->height_ = 2;
  image->width_ = 4;
  assignString(image->encoding_, "mono8");
  image->is_bigendian_ = 0;
  image->step_ = 4;
  const std::vector<std::uint8_t> pixels{10, 11, 12, 13, 20, 21, 22, 23};
  assignSequence(image->data_, std::span<const std::uint8_t>(pixels));
  writer.write(*image);

  std::vector<std::uint8_t> expected{0x00, 0x01, 0x00, 0x00};  // CDR_LE, options 0
  putU32(expected, 1);      // stamp.sec
  putU32(expected, 2);      // stamp.nanosec
  putString(expected, "cam");
  padTo4(expected);
  putU32(expected, 2);      // height
  putU32(expected, 4);      // width
  putString(expected, "mono8");
  expected.push_back(0);    // is_bigendian (octet)
  padTo4(expected);
  putU32(expected, 4);      // step
  putU32(expected, 8);      // data length
  expected.insert(expected.end(), pixels.begin(), pixels.end());
  ASSERT_EQ(expected.size(), 56u);

  struct ddsi_serdata* serdata = nullptr;
  dds_sample_info_t info{};
  dds_return_t n = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((n = dds_takecdr(reader.handle(), &serdata, 1, &info, DDS_ANY_STATE)) == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(n, 1) << "no serialized sample";
  const std::uint32_t size = ddsi_serdata_size(serdata);
  std::vector<std::uint8_t> bytes(size);
  ddsi_serdata_to_ser(serdata, 0, size, bytes.data());
  ddsi_serdata_unref(serdata);
  EXPECT_EQ(bytes, expected);
}

// An odd payload length (50 bytes): Cyclone 0.10 pads the serialized payload to a multiple of
// 4 and records the pad count in the low bits of the encapsulation options (00 01 00 02), as
// DDSI-RTPS 2.3 allows; the 50 payload bytes are still exactly the classic CDR ones. A reader
// that deserialises field by field never looks at the padding (not yet checked against a real
// ROS 2 node: rmw_cyclonedds writes options 0 and no padding).
TEST(CdrTest, OddLengthImageIsPaddedToFourWithPadCountInOptions) {
  useLoopbackConfigUnlessUserSet();
  Participant participant(kDomain);
  Reader<msg::Image> reader(participant, "rt/test/odd_image", reliableQos());
  Writer<msg::Image> writer(participant, "rt/test/odd_image", reliableQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
  Message<msg::Image> image;
  image->header_.stamp_ = msg::Time{1, 2};
  assignString(image->header_.frame_id_, "cam");
  image->height_ = 2;
  image->width_ = 3;
  assignString(image->encoding_, "mono8");
  image->step_ = 3;
  const std::vector<std::uint8_t> pixels{1, 2, 3, 4, 5, 6};
  assignSequence(image->data_, std::span<const std::uint8_t>(pixels));
  writer.write(*image);
  struct ddsi_serdata* serdata = nullptr;
  dds_sample_info_t info{};
  dds_return_t n = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((n = dds_takecdr(reader.handle(), &serdata, 1, &info, DDS_ANY_STATE)) == 0 &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(n, 1);
  const std::uint32_t size = ddsi_serdata_size(serdata);
  std::vector<std::uint8_t> bytes(size);
  ddsi_serdata_to_ser(serdata, 0, size, bytes.data());
  ddsi_serdata_unref(serdata);
  std::vector<std::uint8_t> expected{0x00, 0x01, 0x00, 0x02};  // CDR_LE, 2 bytes of padding
  putU32(expected, 1);
  putU32(expected, 2);
  putString(expected, "cam");
  padTo4(expected);
  putU32(expected, 2);
  putU32(expected, 3);
  putString(expected, "mono8");
  expected.push_back(0);
  padTo4(expected);
  putU32(expected, 3);
  putU32(expected, 6);
  expected.insert(expected.end(), pixels.begin(), pixels.end());
  ASSERT_EQ(expected.size(), 4u + 50u);
  expected.push_back(0);
  expected.push_back(0);
  EXPECT_EQ(bytes, expected);
}

// The 64-bit station id and sequence sit at multiples of 8: after the 9-byte frame id "abcd"
// the station id starts at payload offset 24 (classic CDR), not 20 (XCDR2 aligns to 4), which is
// what a ROS 2 node reading the heartbeat expects.
TEST(CdrTest, StationHeartbeatAlignsItsSixtyFourBitFieldsToEight) {
  useLoopbackConfigUnlessUserSet();
  Participant participant(kDomain);
  Reader<msg::StationHeartbeat> reader(participant, "rt/test/cdr_heartbeat", reliableQos());
  Writer<msg::StationHeartbeat> writer(participant, "rt/test/cdr_heartbeat", reliableQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
  Message<msg::StationHeartbeat> beat;
  beat->header_.stamp_ = msg::Time{1, 2};
  assignString(beat->header_.frame_id_, "abcd");
  beat->station_id_ = 0x0807060504030201ULL;
  beat->sequence_ = 0x1817161514131211ULL;
  assignString(beat->station_name_, "s:1");
  writer.write(*beat);

  std::vector<std::uint8_t> expected{0x00, 0x01, 0x00, 0x00};
  putU32(expected, 1);  // stamp.sec
  putU32(expected, 2);  // stamp.nanosec
  putString(expected, "abcd");
  padTo(expected, 8);
  ASSERT_EQ(expected.size(), 4u + 24u);
  putU64(expected, 0x0807060504030201ULL);  // station_id
  putU64(expected, 0x1817161514131211ULL);  // sequence
  putString(expected, "s:1");
  ASSERT_EQ(expected.size(), 4u + 48u);  // a multiple of 4: no trailing padding
  EXPECT_EQ(takeSerialized(reader.handle()), expected);
}

}  // namespace
}  // namespace pats::comms
