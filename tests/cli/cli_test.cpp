// The `pats` command line as a user runs it: real binary, real files, exit codes and messages.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

namespace {

namespace fs = std::filesystem;

/// CRC-32 of PNG chunks (ISO 3309), to build a header that libpng accepts.
std::uint32_t pngCrc(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

void putBe32(std::string& bytes, std::size_t at, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) bytes[at + k] = static_cast<char>(v >> (24 - 8 * k));
}

struct CliResult {
  int code = -1;
  std::string out, err;
};

class PatsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = "pats_cli_";
    name += ::testing::UnitTest::GetInstance()->current_test_info()->name();
    name += '_';
    name += std::to_string(::getpid());
    dir_ = fs::temp_directory_path() / name;
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "img");
    fs::create_directories(dir_ / "gt");
    // Two synthetic images (an object on a background) with their masks.
    for (int i = 0; i < 2; ++i) {
      cv::Mat img(90, 120, CV_8UC3, cv::Scalar(40 + 30 * i, 120, 60));
      cv::Mat gt = cv::Mat::zeros(90, 120, CV_8UC1);
      const cv::Rect obj(40 + 5 * i, 25, 35, 40);
      img(obj).setTo(cv::Scalar(20, 30, 220));
      gt(obj).setTo(255);
      const std::string file = i == 0 ? "s0.png" : "s1.png";
      cv::imwrite((dir_ / "img" / file).string(), img);
      cv::imwrite((dir_ / "gt" / file).string(), gt);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs bin/pats with the arguments (each single-quoted for the shell).
  CliResult pats(std::initializer_list<std::string> args) const {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    std::string cmd = PATS_BINARY_DIR;
    cmd += "/bin/pats";
    for (const std::string& a : args) {
      cmd += " '";
      cmd += a;
      cmd += "'";
    }
    cmd += " >";
    cmd += out.string();
    cmd += " 2>";
    cmd += err.string();
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  /// True when this build's pats has the subcommand (the layers behind it were built).
  bool hasCommand(const char* name) const { return pats({name, "--help"}).code == 0; }
  void writeBytes(const fs::path& p, const std::string& bytes) const {
    std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  static std::string encoded(const cv::Mat& image, const char* ext) {
    std::vector<uchar> bytes;
    cv::imencode(ext, image, bytes);
    return std::string(bytes.begin(), bytes.end());
  }
  /// Lines of a message (a trailing newline ends the last, it does not start another).
  static std::size_t lineCount(const std::string& text) {
    return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST_F(PatsCli, SaliencyWritesOneMapPerImageAtInputSize) {
  const CliResult r =
      pats({"saliency", "--out", path("maps"), path("img"), "--sheet", path("sheet.png")});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* stem : {"s0", "s1"}) {
    const cv::Mat m =
        cv::imread((dir_ / "maps" / (std::string(stem) + ".png")).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(m.empty()) << stem;
    EXPECT_EQ(m.type(), CV_8UC1);
    EXPECT_EQ(m.size(), cv::Size(120, 90));
    // The red object is the salient part: its centre outscores the corner.
    EXPECT_GT(m.at<uchar>(45, 60), m.at<uchar>(5, 5)) << stem;
  }
  const cv::Mat sheet = cv::imread((dir_ / "sheet.png").string());
  EXPECT_FALSE(sheet.empty());
}

TEST_F(PatsCli, CorruptFileIsReportedAndTheRestProcessed) {
  { std::ofstream(dir_ / "img" / "broken.jpg") << "this is not a JPEG"; }
  const CliResult r = pats({"saliency", "--out", path("maps"), path("img")});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("broken.jpg: not a readable image"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 input(s) failed, 2 processed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "maps" / "s0.png"));
  EXPECT_TRUE(fs::exists(dir_ / "maps" / "s1.png"));
}

TEST_F(PatsCli, EmptyFolderAndMissingPathFail) {
  fs::create_directories(dir_ / "empty");
  const CliResult r = pats({"ucm", "--out", path("u"), path("empty"), path("nothing_here")});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("folder holds no image file"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nothing_here: no such file or folder"), std::string::npos) << r.err;
}

TEST_F(PatsCli, UnknownVariantIsRejected) {
  const CliResult r = pats({"saliency", "--variant", "bogus", "--out", path("m"), path("img")});
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("unknown variant 'bogus'"), std::string::npos) << r.err;
}

TEST_F(PatsCli, UcmAndEvalJson) {
  ASSERT_EQ(pats({"ucm", "--out", path("u"), path("img")}).code, 0);
  EXPECT_EQ(cv::imread((dir_ / "u" / "s0.png").string(), cv::IMREAD_GRAYSCALE).size(),
            cv::Size(120, 90));
  ASSERT_EQ(pats({"saliency", "--out", path("maps"), path("img")}).code, 0);
  const CliResult r = pats(
      {"eval", "--json", "--gt", path("gt"), "--maps", path("maps"), "--plot", path("pr.png")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("n"), 2);
  // A flat object on a flat background is segmented exactly.
  EXPECT_GT(j.at("fbeta").get<double>(), 0.95);
  EXPECT_GT(j.at("mcc").get<double>(), 0.95);
  EXPECT_LT(j.at("mae").get<double>(), 0.2);
  // One threshold for both images cannot beat each image's best, and is a fraction.
  EXPECT_GT(j.at("maxf").get<double>(), 0.9);
  EXPECT_LE(j.at("maxf").get<double>(), j.at("fbeta").get<double>() + 1e-12);
  EXPECT_FALSE(cv::imread((dir_ / "pr.png").string()).empty());
}

TEST_F(PatsCli, EvalReportsMissingMaps) {
  const CliResult r = pats({"eval", "--gt", path("gt"), "--maps", path("img")});
  EXPECT_EQ(r.code, 0) << r.err;  // the images folder holds s0.png, s1.png: read as maps
  fs::remove(dir_ / "img" / "s1.png");
  const CliResult r2 = pats({"eval", "--gt", path("gt"), "--maps", path("img")});
  EXPECT_NE(r2.code, 0);
  EXPECT_NE(r2.err.find("s1.png: no map for this ground truth"), std::string::npos) << r2.err;
}

TEST_F(PatsCli, EvalWithoutAReadablePairPrintsOnlyTheError) {
  fs::create_directories(dir_ / "nomaps");
  { std::ofstream(dir_ / "nomaps" / "s0.png") << "not a PNG"; }
  for (bool json : {false, true}) {
    const CliResult r = json
                            ? pats({"eval", "--json", "--gt", path("gt"), "--maps", path("nomaps")})
                            : pats({"eval", "--gt", path("gt"), "--maps", path("nomaps")});
    EXPECT_NE(r.code, 0);
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_NE(r.err.find("s0.png: not a readable map"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("s1.png: no map for this ground truth"), std::string::npos) << r.err;
  }
}

TEST_F(PatsCli, BenchJsonHasStagesPeerAndScaling) {
  const CliResult r =
      pats({"bench", "--json", "--repeat", "1", "--scaling-images", "1", path("img")});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"colour", "gradient", "watershed", "foundation", "clustering", "saliency"}) {
    EXPECT_GE(j.at("median_ms").at(k).get<double>(), 0.0) << k;
  }
  EXPECT_GT(j.at("median_ms_total").get<double>(), 0.0);
  EXPECT_GT(j.at("median_ms_peer").get<double>(), 0.0);
  EXPECT_EQ(j.at("scaling").size(), 4u);
  EXPECT_GT(j.at("peak_rss_mb").get<double>(), 0.0);
}

// Two inputs with one stem would write one map twice: refused before any work.
TEST_F(PatsCli, SaliencyRefusesTwoInputsWithOneStem) {
  fs::create_directories(dir_ / "other");
  fs::copy_file(dir_ / "img" / "s0.png", dir_ / "other" / "s0.png");
  const CliResult r = pats({"saliency", "--out", path("maps"), path("img"), path("other")});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "pats: " + path("img") + "/s0.png and " + path("other") +
                       "/s0.png would both write " + path("maps") +
                       "/s0.png; rename one or run them with different --out\n");
  EXPECT_FALSE(fs::exists(dir_ / "maps" / "s1.png"));
  // A map over its own input (--out the input folder) is refused the same way.
  const CliResult over = pats({"saliency", "--out", path("img"), path("img") + "/s0.png"});
  EXPECT_EQ(over.code, 2);
  EXPECT_NE(over.err.find("would overwrite it"), std::string::npos) << over.err;
}

// A map, the contact sheet, the PR plot and the clicks CSV written to a full disk: non-zero, one
// line.
TEST_F(PatsCli, WriteFailuresExitNonZeroWithOneLine) {
  fs::create_directories(dir_ / "maps");
  fs::create_symlink("/dev/full", dir_ / "maps" / "s0.png");
  const CliResult map = pats({"saliency", "--out", path("maps"), path("img")});
  EXPECT_EQ(map.code, 2);
  EXPECT_EQ(map.err, "pats: " + path("maps") + "/s0.png: cannot write: No space left on device\n");
  const CliResult sheet =
      pats({"ucm", "--out", path("u"), "--sheet", "/dev/full", path("img")});
  EXPECT_EQ(sheet.code, 2);
  EXPECT_EQ(sheet.err, "pats: /dev/full: cannot write: No space left on device\n");
  const CliResult folder =
      pats({"ucm", "--out", path("u"), "--sheet", path("no_such_folder") + "/sheet.png", path("img")});
  EXPECT_EQ(folder.code, 2);
  EXPECT_EQ(lineCount(folder.err), 1u) << folder.err;
  EXPECT_NE(folder.err.find("No such file or directory"), std::string::npos) << folder.err;
  ASSERT_EQ(pats({"saliency", "--out", path("m2"), path("img")}).code, 0);
  const CliResult plot =
      pats({"eval", "--gt", path("gt"), "--maps", path("m2"), "--plot", "/dev/full"});
  EXPECT_NE(plot.code, 0);
  EXPECT_NE(plot.err.find("pats: /dev/full: cannot write: No space left on device"),
            std::string::npos)
      << plot.err;
  if (!hasCommand("clicks")) return;
  const CliResult csv = pats({"clicks", "--images", path("img"), "--gt", path("gt"), "--no-grabcut",
                              "--max-clicks", "2", "--csv", "/dev/full"});
  EXPECT_EQ(csv.code, 2);
  EXPECT_EQ(csv.err, "pats: /dev/full: cannot write: No space left on device\n");
}

TEST_F(PatsCli, NonFiniteAndOutOfRangeNumbersAreRejected) {
  for (const char* bad : {"nan", "inf", "101", "1e9", "3x"}) {
    const CliResult r = pats({"saliency", "--gradient-quantum", bad, "--out", path("m"), path("img")});
    EXPECT_NE(r.code, 0) << bad;
    EXPECT_NE(r.err.find("is not a finite number in [0, 100]"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "m")) << bad;
  }
  EXPECT_NE(pats({"bench", "--gradient-quantum", "nan", path("img")}).code, 0);
  if (!hasCommand("grasp")) return;
  writeBytes(dir_ / "c.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"
                             "HEIGHT 2\nDATA ascii\n1 2 3\n4 5 6\n");
  const CliResult base = pats({"grasp", "--pcd", path("c.pcd"), "--label", "2", "--base-forward", "nan"});
  EXPECT_NE(base.code, 0);
  EXPECT_NE(base.err.find("is not a finite number"), std::string::npos) << base.err;
  const CliResult gravity =
      pats({"grasp", "--pcd", path("c.pcd"), "--mask", path("gt") + "/s0.png", "--gravity", "0,nan,1"});
  EXPECT_NE(gravity.code, 0);
  EXPECT_NE(gravity.err.find("finite numbers"), std::string::npos) << gravity.err;
}

// libjpeg only warns about a JPEG cut in half and OpenCV returns a partly grey image.
TEST_F(PatsCli, TruncatedJpegAndPngAreUnreadable) {
  cv::Mat img(240, 320, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
  const std::string jpeg = encoded(img, ".jpg"), png = encoded(img, ".png");
  writeBytes(dir_ / "img" / "half.jpg", jpeg.substr(0, jpeg.size() / 2));
  writeBytes(dir_ / "img" / "short.png", png.substr(0, png.size() / 2));
  writeBytes(dir_ / "img" / "whole.jpg", jpeg + std::string(16, '\0'));  // trailing bytes: fine
  const CliResult r = pats({"saliency", "--out", path("maps"), path("img")});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(path("img") + "/half.jpg: not a readable image: truncated (the JPEG data "
                                     "ends before its end-of-image marker)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(path("img") + "/short.png: not a readable image: truncated (the PNG data "
                                     "ends before its IEND chunk)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("2 input(s) failed, 3 processed"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "maps" / "whole.png"));
  EXPECT_FALSE(fs::exists(dir_ / "maps" / "half.png"));
  EXPECT_FALSE(fs::exists(dir_ / "maps" / "short.png"));
}

// A PNG whose header says 20000 x 20000 (a valid IHDR): refused from the header, not decoded.
TEST_F(PatsCli, HugeImageIsRefusedBeforeDecoding) {
  std::string png = encoded(cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)), ".png");
  constexpr std::size_t kIhdrType = 12, kIhdrData = 16, kIhdrCrc = 29;
  putBe32(png, kIhdrData, 20000);
  putBe32(png, kIhdrData + 4, 20000);
  putBe32(png, kIhdrCrc, pngCrc(png.substr(kIhdrType, 4 + 13)));
  writeBytes(dir_ / "img" / "huge.png", png);
  const CliResult r = pats({"saliency", "--out", path("maps"), path("img") + "/huge.png"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(path("img") + "/huge.png: 20000 x 20000 pixels is more than pats reads "
                                     "(50 megapixels)"),
            std::string::npos)
      << r.err;
}

// Clouds a new user meets: an interrupted copy (real header, zero body), an absurd COUNT, and a
// 181-byte ASCII header declaring 10000 x 10000 points. One line each, exit 2, no crash.
TEST_F(PatsCli, GraspReportsBrokenCloudsInOneLine) {
  if (!hasCommand("grasp")) GTEST_SKIP() << "pats grasp is not part of this build";
  const std::string head = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\n"
                           "FIELDS x y z rgba\nSIZE 4 4 4 4\nTYPE F F F U\n";
  writeBytes(dir_ / "zero.pcd", head + "COUNT 1 1 1 1\nWIDTH 640\nHEIGHT 480\n"
                                "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 307200\nDATA binary_compressed\n" +
                                    std::string(1 << 20, '\0'));
  writeBytes(dir_ / "count.pcd", head + "COUNT 1 1 1073741824 1\nWIDTH 640\nHEIGHT 480\n"
                                 "DATA binary\n" + std::string(4096, '\x01'));
  writeBytes(dir_ / "big.pcd", head + "COUNT 1 1 1 1\nWIDTH 10000\nHEIGHT 10000\nDATA ascii\n"
                               "0 0 1 0\n");
  const std::pair<const char*, std::string> cases[] = {
      {"zero.pcd", "the 1048576 bytes after the header are all zero (an interrupted copy?)"},
      {"count.pcd", "field z: COUNT 1073741824 makes a point larger than pats reads"},
      {"big.pcd", "ascii data truncated: 8 bytes cannot hold 100000000 points of 4 values"}};
  for (const auto& [file, why] : cases) {
    const CliResult r = pats({"grasp", "--pcd", path(file), "--label", "2", "--no-plan"});
    EXPECT_EQ(r.code, 2) << file;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("pats: " + path(file) + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
  }
}

}  // namespace
