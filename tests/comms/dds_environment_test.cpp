#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include "pats/comms/dds_environment.hpp"
#include "pats/comms/participant.hpp"

namespace pats::comms {
namespace {

TEST(DdsEnvironmentTest, DomainFromFlagThenRosDomainIdThenZero) {
  ASSERT_EQ(unsetenv("ROS_DOMAIN_ID"), 0);
  EXPECT_EQ(resolveDomainId(std::nullopt), 0u);
  ASSERT_EQ(setenv("ROS_DOMAIN_ID", "17", 1), 0);
  EXPECT_EQ(resolveDomainId(std::nullopt), 17u);
  EXPECT_EQ(resolveDomainId(5), 5u);
  ASSERT_EQ(setenv("ROS_DOMAIN_ID", "seventeen", 1), 0);
  EXPECT_THROW(resolveDomainId(std::nullopt), std::invalid_argument);
  ASSERT_EQ(unsetenv("ROS_DOMAIN_ID"), 0);
  EXPECT_THROW(resolveDomainId(233), std::invalid_argument);
  EXPECT_THROW(resolveDomainId(-1), std::invalid_argument);
  EXPECT_THROW(parseDomainId("12x"), std::invalid_argument);
  EXPECT_EQ(parseDomainId("232"), 232u);
}

TEST(DdsEnvironmentTest, LoopbackConfigOnlyWhenUserSetNone) {
  ASSERT_EQ(setenv("CYCLONEDDS_URI", "file:///etc/my-cyclone.xml", 1), 0);
  EXPECT_EQ(useLoopbackConfigUnlessUserSet(), DdsConfigSource::kUser);
  EXPECT_STREQ(std::getenv("CYCLONEDDS_URI"), "file:///etc/my-cyclone.xml");
  ASSERT_EQ(unsetenv("CYCLONEDDS_URI"), 0);
  EXPECT_EQ(useLoopbackConfigUnlessUserSet(), DdsConfigSource::kLoopback);
  const std::string uri = std::getenv("CYCLONEDDS_URI");
  EXPECT_NE(uri.find("<NetworkInterface name=\"lo\""), std::string::npos);
  EXPECT_NE(uri.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
}

TEST(DdsEnvironmentTest, RealtimeReceiveThreadOnlyWhenPermittedAndNotRefused) {
  const std::string plain = loopbackConfig(false);
  const std::string realtime = loopbackConfig(true);
  EXPECT_EQ(plain, std::string(loopbackConfigXml()));
  EXPECT_EQ(plain.find("<Threads>"), std::string::npos);
  const std::size_t threads = realtime.find("<Thread Name=\"recv\">");
  ASSERT_NE(threads, std::string::npos);
  EXPECT_NE(realtime.find("<Class>realtime</Class><Priority>10</Priority>"), std::string::npos);
  EXPECT_LT(threads, realtime.rfind("</Domain>"));  // inside the Domain element

  ASSERT_EQ(unsetenv("CYCLONEDDS_URI"), 0);
  EXPECT_EQ(describeDdsConfig(), "Cyclone default (CYCLONEDDS_URI unset)");
  ASSERT_EQ(setenv("PATS_DDS_REALTIME_RECEIVE", "0", 1), 0);
  EXPECT_EQ(useLoopbackConfigUnlessUserSet(), DdsConfigSource::kLoopback);
  EXPECT_EQ(std::getenv("CYCLONEDDS_URI"), plain);
  EXPECT_EQ(describeDdsConfig(), "loopback");
  ASSERT_EQ(unsetenv("PATS_DDS_REALTIME_RECEIVE"), 0);
  ASSERT_EQ(unsetenv("CYCLONEDDS_URI"), 0);
  EXPECT_EQ(useLoopbackConfigUnlessUserSet(), DdsConfigSource::kLoopback);
  const bool permitted = realtimeThreadsPermitted();
  EXPECT_EQ(std::getenv("CYCLONEDDS_URI"), permitted ? realtime : plain);
  EXPECT_EQ(describeDdsConfig(), permitted ? "loopback, realtime receive thread" : "loopback");
  // Cyclone accepts the configuration chosen: a participant comes up.
  EXPECT_NO_THROW(Participant(53));
  ASSERT_EQ(setenv("CYCLONEDDS_URI", "file:///etc/my-cyclone.xml", 1), 0);
  EXPECT_EQ(describeDdsConfig(), "user CYCLONEDDS_URI");
  ASSERT_EQ(unsetenv("CYCLONEDDS_URI"), 0);
}

TEST(DdsEnvironmentTest, CompiledInConfigIsTheResourceFile) {
  FILE* f = std::fopen(PATS_SOURCE_DIR "/resources/dds/loopback.xml", "rb");
  ASSERT_NE(f, nullptr);
  std::string text;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  EXPECT_EQ(std::string(loopbackConfigXml()), text);
}

// The configuration asks for the buffer kLoopbackReceiveBufferBytes says (they must not drift
// apart); the host's cap is read from rmem_max, and below it the start-up warning names the fix.
TEST(DdsEnvironmentTest, ReceiveBufferLimitAndTheWarningBelowWhatTheConfigAsksFor) {
  EXPECT_NE(std::string(loopbackConfigXml()).find("<SocketReceiveBufferSize min=\"default\" max=\"" +
                                                  std::to_string(kLoopbackReceiveBufferBytes >> 20) + "MB\""),
            std::string::npos);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pats-rmem-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  EXPECT_EQ(socketReceiveBufferLimit(write("stock", "4194304\n")), std::optional<std::size_t>(4194304));
  EXPECT_EQ(socketReceiveBufferLimit(write("raised", "67108864")), std::optional<std::size_t>(67108864));
  EXPECT_EQ(socketReceiveBufferLimit(write("garbage", "lots\n")), std::nullopt);
  EXPECT_EQ(socketReceiveBufferLimit(write("empty", "")), std::nullopt);
  EXPECT_EQ(socketReceiveBufferLimit(dir / "absent"), std::nullopt);
  std::filesystem::remove_all(dir);
  // This host's own value can be read.
  EXPECT_TRUE(socketReceiveBufferLimit().has_value());

  const auto warning = receiveBufferWarning(4194304);
  ASSERT_TRUE(warning.has_value());
  EXPECT_NE(warning->find("net.core.rmem_max is 4 MB, below the 32 MB"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("sysctl -w net.core.rmem_max=67108864"), std::string::npos) << *warning;
  EXPECT_EQ(receiveBufferWarning(kLoopbackReceiveBufferBytes), std::nullopt);
  EXPECT_EQ(receiveBufferWarning(67108864), std::nullopt);
  EXPECT_EQ(receiveBufferWarning(std::nullopt), std::nullopt);
}

}  // namespace
}  // namespace pats::comms
