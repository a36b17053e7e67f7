// The `pats` command line as a user runs it: real binary, real files, exit codes and messages.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

namespace {

namespace fs = std::filesystem;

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

}  // namespace
