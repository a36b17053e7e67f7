#include "pats/session/pcd_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "pats/session/labelled_scene.hpp"

namespace pats::session {
namespace {

const std::string kMosd = std::string(PATS_SHARED_DATA_DIR) + "/rgbd/pcl_mosd";

std::vector<std::uint8_t> bytesOf(const std::string& text) {
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

std::string header(const std::string& data, int width = 2, int height = 1, int points = 2) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y label\nSIZE 4 4 4\nTYPE F F U\nCOUNT 1 1 1\n"
         "WIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

/// Throws PcdError whose message contains `fragment`.
void expectPcdError(const std::vector<std::uint8_t>& bytes, const std::string& fragment) {
  try {
    parsePcd(bytes, "test.pcd");
    ADD_FAILURE() << "no error; expected one containing '" << fragment << "'";
  } catch (const PcdError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("test.pcd: ", 0), 0u) << e.what();
  }
}

bool sameValues(const PcdCloud& a, const PcdCloud& b) {
  if (a.width != b.width || a.height != b.height || a.pointStep != b.pointStep ||
      a.fields.size() != b.fields.size())
    return false;
  for (std::size_t i = 0; i < a.pointCount(); ++i)
    for (const PcdField& f : a.fields)
      for (int e = 0; e < f.count; ++e) {
        if (f.type == 'F' && f.size == 4) {
          const float x = a.value<float>(i, f, e), y = b.value<float>(i, f, e);
          if (!(x == y || (std::isnan(x) && std::isnan(y)))) return false;
        } else if (std::memcmp(a.data.data() + i * a.pointStep + f.offset + e * f.size,
                               b.data.data() + i * b.pointStep + f.offset + e * f.size,
                               static_cast<std::size_t>(f.size)) != 0) {
          return false;
        }
      }
  return true;
}

TEST(PcdReader, ReadsAscii) {
  const PcdCloud c = parsePcd(bytesOf(header("ascii") + "1.5 -2 7\nnan 3.25 4294967295\n"));
  EXPECT_EQ(c.width, 2);
  EXPECT_EQ(c.height, 1);
  EXPECT_FALSE(c.organized());
  EXPECT_EQ(c.pointStep, 12);
  ASSERT_NE(c.field("label"), nullptr);
  EXPECT_EQ(c.field("rgb"), nullptr);
  const PcdField& x = *c.field("x");
  const PcdField& label = *c.field("label");
  EXPECT_FLOAT_EQ(c.value<float>(0, x), 1.5f);
  EXPECT_TRUE(std::isnan(c.value<float>(1, x)));
  EXPECT_FLOAT_EQ(c.value<float>(1, *c.field("y")), 3.25f);
  EXPECT_EQ(c.value<std::uint32_t>(0, label), 7u);
  EXPECT_EQ(c.value<std::uint32_t>(1, label), 4294967295u);
}

TEST(PcdReader, ReadsBinaryAndCompressedLikeAscii) {
  const PcdCloud ascii = parsePcd(bytesOf(header("ascii") + "1.5 -2 7\n0.25 3 9\n"));
  for (PcdEncoding enc : {PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed, PcdEncoding::kAscii}) {
    const PcdCloud back = parsePcd(writePcd(ascii, enc));
    EXPECT_EQ(back.encoding, enc);
    EXPECT_TRUE(sameValues(ascii, back));
  }
}

TEST(PcdReader, RejectsMalformedHeaders) {
  expectPcdError(bytesOf(""), "no DATA line");
  expectPcdError(bytesOf("\xff\xd8\xff\xe0 JFIF binary junk"), "unknown header keyword");
  std::string h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("SIZE 4 4 4"), 10, "SIZE 4 4  ")), "different numbers");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("TYPE F F U"), 10, "TYPE F F X")), "not F, U or I");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("SIZE 4 4 4"), 10, "SIZE 4 3 4")), "not 1, 2, 4 or 8");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("VERSION 0.7"), 11, "VERSION 0.5")), "version 0.7");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("VERSION 0.7\n"), 12, "")), "no VERSION");
  expectPcdError(bytesOf(header("binary", 2, 1, 3)), "differs from WIDTH x HEIGHT");
  expectPcdError(bytesOf(header("zip")), "unknown encoding");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("WIDTH 2"), 7, "WIDTH x")), "not an integer");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("WIDTH 2"), 7, "WIDTH 0")), "out of range");
}

TEST(PcdReader, RejectsBadData) {
  expectPcdError(bytesOf(header("ascii") + "1 2 3\n"), "ends at point 1");
  expectPcdError(bytesOf(header("ascii") + "1 2 3\n4 five 6\n"), "is not a number");
  expectPcdError(bytesOf(header("ascii") + "1 2 3\n4 5 -6\n"), "unsigned");
  expectPcdError(bytesOf(header("ascii") + "1 2 3\n4 5 6\n7\n"), "after the last point");
  expectPcdError(bytesOf(header("binary") + std::string(23, '\0')), "truncated");
  expectPcdError(bytesOf(header("binary") + std::string(24, '\0') + "x"), "non-zero bytes");
  EXPECT_EQ(parsePcd(bytesOf(header("binary") + std::string(30, '\0'))).data.size(), 24u);
  expectPcdError(bytesOf(header("binary_compressed") + "\x01\x00"), "no sizes");
  // Announces 24 unpacked bytes correctly but a stream that is a dangling back reference.
  std::string bad = header("binary_compressed");
  bad += std::string("\x02\x00\x00\x00\x18\x00\x00\x00", 8) + std::string("\x20\x00", 2);
  expectPcdError(bytesOf(bad), "before the output");
  std::string wrongSize = header("binary_compressed");
  wrongSize += std::string("\x02\x00\x00\x00\x10\x00\x00\x00", 8) + "ab";
  expectPcdError(bytesOf(wrongSize), "unpacks to 16 bytes");
  std::string shortStream = header("binary_compressed");
  shortStream += std::string("\x09\x00\x00\x00\x18\x00\x00\x00", 8) + "ab";
  expectPcdError(bytesOf(shortStream), "compressed data truncated");
}

TEST(PcdReader, CorruptCompressedStreamsNeverCrash) {
  PcdCloud cloud = parsePcd(bytesOf(header("ascii") + "1.5 -2 7\n0.25 3 9\n"));
  const std::vector<std::uint8_t> good = writePcd(cloud, PcdEncoding::kBinaryCompressed);
  const std::size_t body = header("binary_compressed").size() + 8;
  ASSERT_LT(body, good.size());
  std::mt19937 rng(3);
  int rejected = 0;
  for (int k = 0; k < 300; ++k) {
    std::vector<std::uint8_t> bytes = good;
    std::uniform_int_distribution<std::size_t> at(body, bytes.size() - 1);
    bytes[at(rng)] = static_cast<std::uint8_t>(rng());
    try {
      parsePcd(bytes);
    } catch (const PcdError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 0);
}

TEST(Lzf, RoundTripsAndDetectsSizeMismatch) {
  std::vector<std::uint8_t> data;
  std::mt19937 rng(5);
  for (int i = 0; i < 20000; ++i)
    data.push_back(static_cast<std::uint8_t>(i % 97 < 60 ? i % 7 : rng() & 0xff));
  const std::vector<std::uint8_t> packed = lzfCompress(data);
  EXPECT_LT(packed.size(), data.size());
  EXPECT_EQ(lzfDecompress(packed, data.size()), data);
  EXPECT_THROW(lzfDecompress(packed, data.size() + 1), PcdError);
  EXPECT_THROW(lzfDecompress(packed, data.size() - 1), PcdError);
  EXPECT_TRUE(lzfDecompress({}, 0).empty());
}

TEST(PcdReader, MissingFile) {
  try {
    readPcd("/nonexistent/scene.pcd");
    FAIL() << "no error";
  } catch (const PcdError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

class MosdFiles : public ::testing::TestWithParam<std::string> {};

TEST_P(MosdFiles, ReadAsLabelledScenes) {
  const std::string path = kMosd + "/" + GetParam();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not there";
  const PcdCloud cloud = readPcd(path);
  EXPECT_EQ(cloud.encoding, PcdEncoding::kBinaryCompressed);
  EXPECT_EQ(cloud.width, 640);
  EXPECT_EQ(cloud.height, 480);
  EXPECT_EQ(cloud.pointStep, 20);
  const PcdField* z = cloud.field("z");
  const PcdField* label = cloud.field("label");
  ASSERT_NE(z, nullptr);
  ASSERT_NE(label, nullptr);
  // README.mOSD.md: label 0 is exactly the invalid (NaN) points; table 1–9, objects 20 and up.
  std::size_t invalid = 0;
  for (std::size_t i = 0; i < cloud.pointCount(); ++i) {
    const std::uint32_t l = cloud.value<std::uint32_t>(i, *label);
    const bool nan = std::isnan(cloud.value<float>(i, *z));
    if (l == 0) {
      ++invalid;
      ASSERT_TRUE(nan) << "point " << i;
    } else {
      ASSERT_FALSE(nan) << "point " << i;
      ASSERT_TRUE(l < 10 || l >= 20) << "label " << l;
    }
  }
  EXPECT_LT(invalid, cloud.pointCount());
  const LabelledScene scene = labelledSceneFromCloud(cloud, path);
  EXPECT_EQ(scene.image.size(), cv::Size(640, 480));
  ASSERT_FALSE(scene.objects.empty());
  EXPECT_GE(scene.objects.front(), kMosdFirstObject);
  int objectPixels = 0;
  for (int k : scene.objects) {
    const int area = cv::countNonZero(scene.objectMask(k));
    EXPECT_GT(area, 0);
    objectPixels += area;
  }
  EXPECT_LT(objectPixels, 640 * 480);
  // The image is not blank.
  cv::Scalar mean, stddev;
  cv::meanStdDev(scene.image, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);
}

TEST_P(MosdFiles, SurviveReencodingAndTruncation) {
  const std::string path = kMosd + "/" + GetParam();
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not there";
  const PcdCloud cloud = readPcd(path);
  EXPECT_TRUE(sameValues(cloud, parsePcd(writePcd(cloud, PcdEncoding::kBinaryCompressed))));
  EXPECT_TRUE(sameValues(cloud, parsePcd(writePcd(cloud, PcdEncoding::kBinary))));
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  // The files end in 3889 bytes of zero padding; cutting into the stream itself must fail.
  const std::size_t full = bytes.size();
  bytes.resize(full - 3889);
  EXPECT_TRUE(sameValues(cloud, parsePcd(bytes, path)));
  bytes.resize(full - 4000);
  EXPECT_THROW(parsePcd(bytes, path), PcdError);
  bytes.resize(full);
  bytes.back() = 1;  // non-zero after the stream
  EXPECT_THROW(parsePcd(bytes, path), PcdError);
  bytes.resize(300);
  EXPECT_THROW(parsePcd(bytes, path), PcdError);
}

INSTANTIATE_TEST_SUITE_P(Mosd, MosdFiles,
                         ::testing::Values("test0.pcd", "test16.pcd", "test24.pcd", "test31.pcd",
                                           "test35.pcd"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return param.param.substr(0, param.param.find('.'));
                         });

TEST(LabelledScene, NeedsAnOrganizedCloudWithLabelsAndColour) {
  PcdCloud flat = parsePcd(bytesOf(header("ascii") + "1 2 3\n4 5 6\n"));
  EXPECT_THROW(labelledSceneFromCloud(flat), PcdError);
  PcdCloud organized = parsePcd(bytesOf(header("ascii", 1, 2, 2) + "1 2 3\n4 5 6\n"));
  EXPECT_THROW(labelledSceneFromCloud(organized), PcdError);  // no colour field
}

}  // namespace
}  // namespace pats::session
