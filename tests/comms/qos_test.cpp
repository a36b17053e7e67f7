// QoS profiles on real Cyclone: transient-local status reaches a late joiner, keep-all commands
// arrive complete and in order, a best-effort reader does not match a reliable-only request.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"

namespace pats::comms {
namespace {

Message<msg::ExecutorStatus> status(const std::string& text) {
  Message<msg::ExecutorStatus> s;
  setHeader(s->header_, Clock::now(), "");
  assignString(s->message_, text);
  return s;
}

TEST(QosTest, LateJoinerGetsLastStatus) {
  useLoopbackConfigUnlessUserSet();
  Participant executor(42);
  const TopicCatalog topics;
  Writer<msg::ExecutorStatus> writer(executor, topics.status(), statusQos());
  for (int i = 1; i <= 3; ++i) writer.write(*status("status " + std::to_string(i)));

  // The operator starts after the status was published (second participant, same domain).
  Participant operator_station(42);
  Reader<msg::ExecutorStatus> reader(operator_station, topics.status(), statusQos());
  auto got = reader.take(std::chrono::seconds(10));
  ASSERT_TRUE(got.has_value()) << "late joiner did not receive the transient-local status";
  EXPECT_EQ(viewString((*got)->message_), "status 3");  // keep last 1: only the newest
  EXPECT_FALSE(reader.take(std::chrono::milliseconds(200)).has_value());
}

TEST(QosTest, VolatileReaderMissesEarlierSamples) {
  useLoopbackConfigUnlessUserSet();
  Participant a(47);
  Writer<msg::ExecutorStatus> writer(a, "rt/test/volatile", reliableQos());
  writer.write(*status("before"));
  Participant b(47);
  Reader<msg::ExecutorStatus> reader(b, "rt/test/volatile", reliableQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
  EXPECT_FALSE(reader.take(std::chrono::milliseconds(300)).has_value());
}

TEST(QosTest, KeepAllCommandsArriveCompleteAndInOrder) {
  useLoopbackConfigUnlessUserSet();
  Participant op(48);
  Participant ex(48);
  const TopicCatalog topics;
  Reader<msg::Command> reader(ex, topics.command(), commandQos());
  Writer<msg::Command> writer(op, topics.command(), commandQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
  constexpr int kCount = 500;
  for (int i = 0; i < kCount; ++i) {
    Message<msg::Command> c;
    assignString(c->request_id_, std::to_string(i));
    c->action_ = pats_msgs_msg_dds__Command_Constants_ACTION_CONFIRM_;
    writer.write(*c);
  }
  for (int i = 0; i < kCount; ++i) {
    auto c = reader.take(std::chrono::seconds(10));
    ASSERT_TRUE(c.has_value()) << "command " << i << " lost";
    EXPECT_EQ(viewString((*c)->request_id_), std::to_string(i));
  }
}

TEST(QosTest, ReliableReaderDoesNotMatchBestEffortWriter) {
  useLoopbackConfigUnlessUserSet();
  Participant p(49);
  Reader<msg::Image> reliable_reader(p, "rt/test/mismatch", reliableQos());
  Reader<msg::Image> sensor_reader(p, "rt/test/mismatch", sensorQos());
  Writer<msg::Image> writer(p, "rt/test/mismatch", sensorQos());
  ASSERT_TRUE(writer.waitForReaders(1, std::chrono::seconds(10)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(writer.matchedReaders(), 1u);  // only the best-effort reader
  EXPECT_EQ(reliable_reader.matchedWriters(), 0u);
  EXPECT_EQ(sensor_reader.matchedWriters(), 1u);
}

// The compiled-in loopback configuration is what Cyclone actually runs with: it selects only
// `lo` and no multicast (read back from Cyclone's own configuration trace).
TEST(LoopbackConfigTest, CycloneSelectsLoopbackOnlyWithoutMulticast) {
  ASSERT_EQ(unsetenv("CYCLONEDDS_URI"), 0);
  ASSERT_EQ(useLoopbackConfigUnlessUserSet(), DdsConfigSource::kLoopback);
  const std::string trace = ::testing::TempDir() + "pats_comms_cyclone_config.log";
  std::remove(trace.c_str());
  const std::string uri = std::string(std::getenv("CYCLONEDDS_URI")) +
                          ",<Tracing><Verbosity>config</Verbosity><OutputFile>" + trace +
                          "</OutputFile></Tracing>";
  ASSERT_EQ(setenv("CYCLONEDDS_URI", uri.c_str(), 1), 0);
  {
    Participant p(50);
  }
  std::ifstream in(trace);
  ASSERT_TRUE(in.good()) << "Cyclone wrote no trace to " << trace;
  const std::string log((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(log.find("selected interfaces: lo "), std::string::npos) << log;
  EXPECT_NE(log.find("AllowMulticast/#text: false {1}"), std::string::npos);
  EXPECT_NE(log.find("Peer[@Address]: 127.0.0.1 {1}"), std::string::npos);
  EXPECT_NE(log.find("FragmentSize/#text: 62000 B {1}"), std::string::npos);
}

}  // namespace
}  // namespace pats::comms
