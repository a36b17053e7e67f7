#include "pats/common/pcd_reader.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace pats::common {
namespace {

namespace fs = std::filesystem;

const std::string kMosd = std::string(PATS_SHARED_DATA_DIR) + "/rgbd/pcl_mosd";

std::vector<std::uint8_t> bytesOf(const std::string& text) {
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

std::string header(const std::string& data, int width = 2, int height = 1, int points = 2,
                   const std::string& count = "1 1 1 1") {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT " +
         count + "\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
         "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(points) + "\nDATA " + data + "\n";
}

/// A binary_compressed body: the compressed and uncompressed sizes (little-endian), the stream.
std::vector<std::uint8_t> lzfBody(const std::string& head, std::uint32_t packed,
                                  std::uint32_t unpacked, const std::string& stream) {
  std::string out = head;
  for (std::uint32_t v : {packed, unpacked})
    for (int shift = 0; shift < 32; shift += 8) out += static_cast<char>(v >> shift);
  return bytesOf(out + stream);
}

/// Throws PcdError whose message starts with "test.pcd: " and contains `fragment`.
void expectPcdError(const std::vector<std::uint8_t>& bytes, const std::string& fragment) {
  try {
    (void)parsePcd(bytes, "test.pcd");
    ADD_FAILURE() << "no error; expected one containing '" << fragment << "'";
  } catch (const PcdError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("test.pcd: ", 0), 0u) << e.what();
  }
}

bool samePoint(const CloudPoint& a, const CloudPoint& b) {
  const auto same = [](float x, float y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}

bool sameValues(const OrganizedCloud& a, const OrganizedCloud& b) {
  if (a.width != b.width || a.height != b.height || a.points.size() != b.points.size() ||
      a.rgb != b.rgb || a.labels != b.labels)
    return false;
  for (std::size_t i = 0; i < a.points.size(); ++i)
    if (!samePoint(a.points[i], b.points[i])) return false;
  return true;
}

/// Runs `body` with the address space capped at `bytes` above what the process holds, so an
/// allocation the file does not justify fails as std::bad_alloc instead of passing slowly.
class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(rlim_t extra) {
    getrlimit(RLIMIT_AS, &saved_);
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0;
    statm >> pages;
    rlimit capped = saved_;
    capped.rlim_cur = pages * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + extra;
    active_ = setrlimit(RLIMIT_AS, &capped) == 0;
  }
  ~AddressSpaceCap() { setrlimit(RLIMIT_AS, &saved_); }
  bool active() const { return active_; }

 private:
  rlimit saved_{};
  bool active_ = false;
};

constexpr rlim_t kSmallAllocationLimit = 256u << 20;  // far below the sizes the headers declare

TEST(PcdReader, ReadsAscii) {
  const OrganizedCloud c =
      parsePcd(bytesOf(header("ascii") + "1.5 -2 0.5 7\nnan 3.25 1 4294967295\n"));
  EXPECT_EQ(c.width, 2);
  EXPECT_EQ(c.height, 1);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_TRUE(c.rgb.empty());
  ASSERT_EQ(c.labels.size(), 2u);
  EXPECT_FLOAT_EQ(c.points[0].x, 1.5f);
  EXPECT_FLOAT_EQ(c.points[0].y, -2.0f);
  EXPECT_FLOAT_EQ(c.points[0].z, 0.5f);
  // A point with one non-finite coordinate is a point without a return: all three NaN.
  EXPECT_TRUE(std::isnan(c.points[1].x));
  EXPECT_TRUE(std::isnan(c.points[1].y));
  EXPECT_TRUE(std::isnan(c.points[1].z));
  EXPECT_EQ(c.labels[0], 7u);
  EXPECT_EQ(c.labels[1], 4294967295u);
}

TEST(PcdReader, InfinityIsANoReturnPointAndOtherFieldsAreSkipped) {
  const std::string text =
      "VERSION 0.7\nFIELDS normal_x x y z rgb\nSIZE 8 4 4 8 4\nTYPE F F F F F\nCOUNT 3 1 1 1 1\n"
      "WIDTH 1\nHEIGHT 2\nDATA ascii\n"
      "9 9 9 1 2 3 0\n"
      "9 9 9 inf 2 -inf 0\n";
  const OrganizedCloud c = parsePcd(bytesOf(text));
  EXPECT_FLOAT_EQ(c.points[0].z, 3.0f);  // float64 z read as float
  EXPECT_TRUE(std::isnan(c.points[1].x));
  EXPECT_TRUE(std::isnan(c.points[1].y));
  ASSERT_EQ(c.rgb.size(), 2u);
  EXPECT_TRUE(c.labels.empty());
}

TEST(PcdReader, ReadsBinaryAndCompressedLikeAscii) {
  OrganizedCloud ascii =
      parsePcd(bytesOf(header("ascii", 2, 2, 4) + "1.5 -2 1 7\n0.25 3 2 9\nnan 0 0 0\n4 5 6 8\n"));
  ascii.rgb = {0x102030u, 0x405060u, 0x708090u, 0xa0b0c0u};
  for (PcdEncoding enc :
       {PcdEncoding::kBinary, PcdEncoding::kBinaryCompressed, PcdEncoding::kAscii}) {
    EXPECT_TRUE(sameValues(ascii, parsePcd(writePcd(ascii, enc))));
  }
}

TEST(PcdReader, RejectsMalformedHeaders) {
  expectPcdError(bytesOf(""), "no DATA line");
  expectPcdError(bytesOf("\xff\xd8\xff\xe0 JFIF binary junk"), "unknown header keyword");
  std::string h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("SIZE 4 4 4 4"), 12, "SIZE 4 4 4  ")),
                 "different numbers");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("TYPE F F F U"), 12, "TYPE F F F X")), "not F, U or I");
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("SIZE 4 4 4 4"), 12, "SIZE 4 3 4 4")),
                 "not 1, 2, 4 or 8");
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
  h = header("binary");
  expectPcdError(bytesOf(h.replace(h.find("WIDTH 2"), 7, "WIDTH 99999999999")), "out of range");
}

TEST(PcdReader, NeedsXyzAndWellFormedKnownFields) {
  const std::string xy = "VERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\n"
                         "DATA ascii\n1 2\n";
  expectPcdError(bytesOf(xy), "no x, y and z fields");
  const std::string intZ = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F I\nWIDTH 1\n"
                           "HEIGHT 1\nDATA ascii\n1 2 3\n";
  expectPcdError(bytesOf(intZ), "field z must be one float");
  expectPcdError(bytesOf(header("ascii", 2, 1, 2, "1 1 1 2") + "1 2 3 4 5\n1 2 3 4 5\n"),
                 "field label must be one 4-byte integer");
}

TEST(PcdReader, RejectsBadData) {
  expectPcdError(bytesOf(header("ascii") + "1 2 3 4\n"), "8 bytes cannot hold 2 points");
  expectPcdError(bytesOf(header("ascii") + "1 2 3 4\n        "), "ends at point 1");
  expectPcdError(bytesOf(header("ascii") + "1 2 3 4\n4 five 6 7\n"), "'five' is not a number");
  expectPcdError(bytesOf(header("ascii") + "1 2 3 4\n4 5 6 -7\n"), "unsigned");
  expectPcdError(bytesOf(header("ascii") + "1 2 3 4\n4 5 6 7\n8\n"), "after the last point");
  expectPcdError(bytesOf(header("binary") + std::string(31, '\x01')), "truncated");
  expectPcdError(bytesOf(header("binary") + std::string(32, '\x01') + "x"), "non-zero bytes");
  EXPECT_EQ(parsePcd(bytesOf(header("binary") + std::string(32, '\x01') + std::string(6, '\0')))
                .points.size(),
            2u);  // zero padding after the data is accepted
  expectPcdError(bytesOf(header("binary_compressed") + "\x01\x00"), "no sizes");
  // Announces 32 unpacked bytes correctly but a stream that is a dangling back reference.
  const std::string compressed = header("binary_compressed");
  expectPcdError(lzfBody(compressed, 2, 32, std::string("\x20\x00", 2)), "before the output");
  expectPcdError(lzfBody(compressed, 2, 16, "ab"), "unpacks to 16 bytes");
  expectPcdError(lzfBody(compressed, 9, 32, "ab"), "compressed data truncated");
}

// A real header over a zero-filled body, what an interrupted copy leaves: PCL's reader crashed.
TEST(PcdReader, ZeroFilledBodyIsRefusedInEveryEncoding) {
  for (const char* data : {"binary", "binary_compressed", "ascii"})
    expectPcdError(bytesOf(header(data, 640, 480, 640 * 480) + std::string(640 * 480 * 16, '\0')),
                   "bytes after the header are all zero");
}

TEST(PcdReader, AbsurdCountIsRefusedBeforeAllocating) {
  AddressSpaceCap cap(kSmallAllocationLimit);
  ASSERT_TRUE(cap.active());
  expectPcdError(bytesOf(header("binary", 2, 1, 2, "1 1 1 1073741824") + std::string(64, '\x01')),
                 "field label: COUNT 1073741824 makes a point larger than pats reads");
}

// 181 bytes declaring 10000 × 10000 points: refused from the file size, without the 1.6 GB.
TEST(PcdReader, AsciiDeclaringMorePointsThanTheFileHoldsIsRefusedBeforeAllocating) {
  AddressSpaceCap cap(kSmallAllocationLimit);
  ASSERT_TRUE(cap.active());
  expectPcdError(bytesOf(header("ascii", 10000, 10000, 100000000) + "1 2 3 4\n"),
                 "ascii data truncated: 8 bytes cannot hold 100000000 points");
  expectPcdError(bytesOf(header("binary", 10000, 10000, 100000000) + "1 2 3 4\n"),
                 "binary data truncated: 8 of 1600000000 bytes");
}

TEST(PcdReader, AbsurdLzfSizesAreRefusedBeforeAllocating) {
  AddressSpaceCap cap(kSmallAllocationLimit);
  ASSERT_TRUE(cap.active());
  constexpr std::uint32_t kAbsurd = 0xFFFFFFF0u;
  const std::string compressed = header("binary_compressed");
  // Compressed size 0xFFFFFFF0: more than the file holds.
  expectPcdError(lzfBody(compressed, kAbsurd, 32, "abcd"),
                 "compressed data truncated: 4 of 4294967280 bytes");
  // Uncompressed size 0xFFFFFFF0: not the point data's size.
  expectPcdError(lzfBody(compressed, 4, kAbsurd, "abcd"),
                 "unpacks to 4294967280 bytes, but 2 points of 16 bytes need 32");
  // Consistent sizes, but 4 bytes of LZF cannot make 10000 × 10000 points of 16 bytes.
  expectPcdError(lzfBody(header("binary_compressed", 10000, 10000, 100000000), 4, 1600000000u,
                         "abcd"),
                 "4 bytes of LZF cannot unpack to 1600000000 bytes");
}

TEST(PcdReader, CorruptCompressedStreamsNeverCrash) {
  const OrganizedCloud cloud = parsePcd(bytesOf(header("ascii") + "1.5 -2 1 7\n0.25 3 2 9\n"));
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
      (void)parsePcd(bytes);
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
  EXPECT_LE(data.size(), lzfMaxDecompressedSize(packed.size()));
  EXPECT_EQ(lzfDecompress(packed, data.size()), data);
  EXPECT_THROW((void)lzfDecompress(packed, data.size() + 1), PcdError);
  EXPECT_THROW((void)lzfDecompress(packed, data.size() - 1), PcdError);
  EXPECT_TRUE(lzfDecompress({}, 0).empty());
  // The densest stream: long back references over a run of one byte.
  const std::vector<std::uint8_t> run(100000, 7);
  EXPECT_LE(run.size(), lzfMaxDecompressedSize(lzfCompress(run).size()));
}

TEST(PcdReader, MissingFileAndFolder) {
  try {
    (void)readPcd("/nonexistent/scene.pcd");
    FAIL() << "no error";
  } catch (const PcdError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.pcd: cannot open the file: no such file");
  }
  EXPECT_THROW((void)readPcd(fs::temp_directory_path().string()), PcdError);
}

TEST(PcdReader, ReadsAFileFromDisk) {
  const fs::path path = fs::temp_directory_path() / ("pats_pcd_" + std::to_string(getpid()));
  const OrganizedCloud cloud = parsePcd(bytesOf(header("ascii") + "1.5 -2 1 7\n0.25 3 2 9\n"));
  {
    const auto bytes = writePcd(cloud, PcdEncoding::kBinaryCompressed);
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  EXPECT_TRUE(sameValues(cloud, readPcd(path.string())));
  fs::remove(path);
}

class MosdFiles : public ::testing::TestWithParam<std::string> {};

TEST_P(MosdFiles, ReadWithLabelsAndColours) {
  const std::string path = kMosd + "/" + GetParam();
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not there";
  const OrganizedCloud cloud = readPcd(path);
  EXPECT_EQ(cloud.width, 640);
  EXPECT_EQ(cloud.height, 480);
  ASSERT_EQ(cloud.labels.size(), cloud.size());
  ASSERT_EQ(cloud.rgb.size(), cloud.size());
  // README.mOSD.md: label 0 is exactly the invalid (NaN) points; table 1–9, objects 20 and up.
  std::size_t invalid = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const std::uint32_t l = cloud.labels[i];
    const bool nan = std::isnan(cloud.points[i].z);
    if (l == 0) {
      ++invalid;
      ASSERT_TRUE(nan) << "point " << i;
    } else {
      ASSERT_FALSE(nan) << "point " << i;
      ASSERT_TRUE(l < 10 || l >= 20) << "label " << l;
    }
  }
  EXPECT_LT(invalid, cloud.size());
}

TEST_P(MosdFiles, SurviveReencodingAndTruncation) {
  const std::string path = kMosd + "/" + GetParam();
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not there";
  const OrganizedCloud cloud = readPcd(path);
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
  EXPECT_THROW((void)parsePcd(bytes, path), PcdError);
  bytes.resize(full);
  bytes.back() = 1;  // non-zero after the stream
  EXPECT_THROW((void)parsePcd(bytes, path), PcdError);
  bytes.resize(300);
  EXPECT_THROW((void)parsePcd(bytes, path), PcdError);
}

INSTANTIATE_TEST_SUITE_P(Mosd, MosdFiles,
                         ::testing::Values("test0.pcd", "test16.pcd", "test24.pcd", "test31.pcd",
                                           "test35.pcd"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return param.param.substr(0, param.param.find('.'));
                         });

}  // namespace
}  // namespace pats::common
