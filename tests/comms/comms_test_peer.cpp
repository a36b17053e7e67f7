// The other process of the cross-process comms tests. Roles:
//   status-writer <domain>    publish ExecutorStatus on rt/pats/status every 100 ms until killed
//   grasp-executor <domain>   answer each GraspRequest with a Plan: a rejection when
//                             checkGraspRequest refuses it, else an (empty) proposal; exits
//                             after <count> requests
//   echo <domain> <count>     take <count> Images from rt/test/echo/image_in and PointCloud2s
//                             from rt/test/echo/cloud_in (reliable) and write each back
//                             unchanged on .../image_out and .../cloud_out
// Prints "ready" once its endpoints exist, then one line per event.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/participant.hpp"
#include "pats/comms/reader.hpp"
#include "pats/comms/request_validation.hpp"
#include "pats/comms/topic_names.hpp"
#include "pats/comms/writer.hpp"

namespace pc = pats::comms;

namespace {

void say(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

int statusWriter(dds_domainid_t domain) {
  pc::Participant participant(domain);
  const pc::TopicCatalog topics;
  pc::Writer<pc::msg::ExecutorStatus> writer(participant, topics.status(), pc::statusQos());
  say("ready");
  for (int i = 0;; ++i) {
    pc::Message<pc::msg::ExecutorStatus> status;
    pc::setHeader(status->header_, pc::Clock::now(), "");
    status->state_ = pats_msgs_msg_dds__ExecutorStatus_Constants_STATE_IDLE_;
    pc::assignString(status->message_, "alive " + std::to_string(i));
    writer.write(*status);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

int graspExecutor(dds_domainid_t domain, int count) {
  pc::Participant participant(domain);
  const pc::TopicCatalog topics;
  pc::Reader<pc::msg::GraspRequest> requests(participant, topics.graspRequest(),
                                              pc::commandQos());
  pc::Writer<pc::msg::Plan> plans(participant, topics.plan(), pc::reliableQos());
  say("ready");
  for (int handled = 0; handled < count;) {
    auto request = requests.take(std::chrono::seconds(30));
    if (!request) return 2;
    const std::string id(pc::viewString((*request)->request_id_));
    const auto rejection = pc::checkGraspRequest(**request, pc::Clock::now());
    if (rejection) {
      auto plan = pc::makeRejection(id, pats_msgs_msg_dds__Plan_Constants_KIND_GRASP_, *rejection,
                                    pc::Clock::now(), "base");
      plans.write(*plan);
      say("rejected " + id + " " + rejection->reason);
    } else {
      pc::Message<pc::msg::Plan> plan;
      pc::setHeader(plan->header_, pc::Clock::now(), "base");
      pc::assignString(plan->request_id_, id);
      plan->accepted_ = true;
      plan->pose_.orientation_.w_ = 1.0;
      plans.write(*plan);
      say("accepted " + id);
    }
    ++handled;
  }
  // Let the reliable plans reach the reader before the writer disappears.
  plans.waitForReaders(1, std::chrono::seconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  return 0;
}

int echo(dds_domainid_t domain, int count) {
  pc::Participant participant(domain);
  pc::Reader<pc::msg::Image> images(participant, "rt/test/echo/image_in", pc::reliableQos());
  pc::Writer<pc::msg::Image> images_out(participant, "rt/test/echo/image_out", pc::reliableQos());
  pc::Reader<pc::msg::PointCloud2> clouds(participant, "rt/test/echo/cloud_in", pc::reliableQos());
  pc::Writer<pc::msg::PointCloud2> clouds_out(participant, "rt/test/echo/cloud_out",
                                              pc::reliableQos());
  say("ready");
  for (int i = 0; i < count; ++i) {
    auto image = images.take(std::chrono::seconds(60));
    if (!image) return 2;
    images_out.write(**image);
    auto cloud = clouds.take(std::chrono::seconds(60));
    if (!cloud) return 3;
    clouds_out.write(**cloud);
    say("echoed " + std::to_string(i));
  }
  // Reliable samples still in flight must reach the test before this writer goes away.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s status-writer|grasp-executor <domain> [count]\n", argv[0]);
    return 64;
  }
  try {
    pc::useLoopbackConfigUnlessUserSet();
    const std::string role = argv[1];
    const dds_domainid_t domain = pc::parseDomainId(argv[2]);
    if (role == "status-writer") return statusWriter(domain);
    if (role == "echo") return echo(domain, argc > 3 ? std::atoi(argv[3]) : 1);
    if (role == "grasp-executor") return graspExecutor(domain, argc > 3 ? std::atoi(argv[3]) : 1);
    std::fprintf(stderr, "unknown role %s\n", role.c_str());
    return 64;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "comms_test_peer: %s\n", e.what());
    return 1;
  }
}
