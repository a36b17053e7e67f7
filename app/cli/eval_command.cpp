#include <CLI/CLI.hpp>

#include <filesystem>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "file_io.hpp"
#include "input_files.hpp"
#include "pats/vision/metrics.hpp"

namespace pats::cli {
namespace {

namespace fs = std::filesystem;
using pats::vision::kThresholds;

struct EvalArgs {
  std::string gt, maps, plot;
  bool json = false;
};

/// Draws the benchmark precision–recall curve (one threshold for every image) on white, axes 0…1.
cv::Mat plotPr(const pats::vision::BenchmarkScores& scores) {
  const auto p = scores.meanPrecision(), r = scores.meanRecall();
  constexpr int kSize = 480, kMargin = 50;
  cv::Mat img(kSize + 2 * kMargin, kSize + 2 * kMargin, CV_8UC3, cv::Scalar(255, 255, 255));
  auto pt = [&](double recall, double precision) {
    return cv::Point(kMargin + static_cast<int>(recall * kSize),
                     kMargin + static_cast<int>((1 - precision) * kSize));
  };
  for (int i = 0; i <= 10; ++i) {
    const double v = i / 10.0;
    cv::line(img, pt(v, 0), pt(v, 1), cv::Scalar(230, 230, 230));
    cv::line(img, pt(0, v), pt(1, v), cv::Scalar(230, 230, 230));
    char buf[8];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    cv::putText(img, buf, pt(v, 0) + cv::Point(-10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0});
    cv::putText(img, buf, pt(0, v) + cv::Point(-35, 5), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0});
  }
  cv::rectangle(img, pt(0, 1), pt(1, 0), cv::Scalar(0, 0, 0));
  for (int t = 1; t < kThresholds; ++t) {
    cv::line(img, pt(r[t - 1], p[t - 1]), pt(r[t], p[t]), cv::Scalar(200, 80, 0), 2, cv::LINE_AA);
  }
  char title[96];
  std::snprintf(title, sizeof title, "mean PR curve: max-F %.3f; per-image best F %.3f",
                scores.maxFBeta(), scores.meanFBeta());
  cv::putText(img, title, {kMargin, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "recall", pt(0.45, 0) + cv::Point(0, 40), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              {0, 0, 0});
  cv::putText(img, "precision", {5, kMargin - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  return img;
}

int runEval(const EvalArgs& a) {
  std::vector<std::string> errors;
  const std::vector<fs::path> gts = collectImages({a.gt}, errors);
  pats::vision::BenchmarkScores scores;
  for (const fs::path& g : gts) {
    const fs::path m = fs::path(a.maps) / (g.stem().string() + ".png");
    const cv::Mat gt = cv::imread(g.string(), cv::IMREAD_GRAYSCALE);
    if (gt.empty()) {
      errors.push_back(g.string() + ": not a readable mask");
      continue;
    }
    if (!fs::exists(m)) {
      errors.push_back(m.string() + ": no map for this ground truth");
      continue;
    }
    const cv::Mat map = cv::imread(m.string(), cv::IMREAD_GRAYSCALE);
    if (map.empty()) {
      errors.push_back(m.string() + ": not a readable map");
      continue;
    }
    try {
      scores.add(pats::vision::evaluateMap(map, gt));
    } catch (const std::exception& e) {
      errors.push_back(g.string() + ": " + e.what());
    }
  }
  const std::size_t n = scores.count();
  if (n == 0) {
    // Scores of no image would read as a measurement of zero: report only why.
    if (errors.empty()) errors.push_back("no ground-truth mask found");
    return reportErrors(errors, n);
  }
  if (a.json) {
    nlohmann::json j{{"n", n},
                     {"fbeta", scores.meanFBeta()},
                     {"mcc", scores.meanMcc()},
                     {"maxf", scores.maxFBeta()},
                     {"mae", scores.meanMae()}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(4) << "images " << n << "  per-image Fbeta "
              << scores.meanFBeta() << "  per-image MCC " << scores.meanMcc()
              << "  benchmark max-Fbeta " << scores.maxFBeta() << "  MAE " << scores.meanMae()
              << "\n";
  }
  if (!a.plot.empty()) {
    try {
      writeImage(a.plot, plotPr(scores));
    } catch (const FileError& error) {
      errors.push_back(error.what());
    }
  }
  return reportErrors(errors, n);
}

}  // namespace

void addEvalCommand(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Score saliency maps: per-image optimal-threshold F-beta (beta^2 = 0.3) and MCC, "
      "benchmark max-F-beta (one threshold for all images), MAE");
  cmd->add_option("--gt", args->gt, "Folder of ground-truth masks (<stem>.png, >= 128 = object)")
      ->required();
  cmd->add_option("--maps", args->maps, "Folder of maps (<stem>.png)")->required();
  cmd->add_flag("--json", args->json,
                "Print {\"n\", \"fbeta\", \"mcc\", \"maxf\", \"mae\"} as JSON (fbeta, mcc: "
                "per-image best, averaged; maxf: benchmark-wide)");
  cmd->add_option("--plot", args->plot,
                  "Write the benchmark precision-recall curve (means over images) to this PNG");
  cmd->callback([args] {
    const int rc = runEval(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pats::cli
