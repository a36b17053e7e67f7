#include "clicks_command.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "file_io.hpp"
#include "input_files.hpp"
#include "pats/common/pcd_reader.hpp"
#include "pats/session/labelled_scene.hpp"
#include "pats/session/simulated_operator.hpp"
#include "pats/vision/segmenter.hpp"

namespace pats::cli {
namespace {

namespace fs = std::filesystem;
using session::ClickSummary;
using session::ClickTrace;

/// Ground truth is binarised as in the saliency benchmarks (ALGORITHMS.md §3).
constexpr int kGtThreshold = 128;
constexpr const char* kGtExtension = ".png";

struct ClicksArgs {
  std::string images, gt, csv, variant;
  std::vector<std::string> pcds;
  bool json = false;
  bool noGrabCut = false;
  bool ladder = false;
  int maxClicks = session::kDefaultMaxClicks;
  int planClicks = session::kDefaultMaxPlanClicks;
  int limit = 0;
};

/// One image with the objects to segment in it.
struct Scene {
  std::string name;
  cv::Mat image;  ///< BGR
  std::vector<std::pair<std::string, cv::Mat1b>> objects;
};

struct Row {
  std::string object;
  ClickTrace pats, grabcut;
};

nlohmann::ordered_json toJson(const ClickSummary& s) {
  return {{"iou1", s.iou1}, {"share1_85", s.share1_85}, {"noc85", s.noc85}, {"noc90", s.noc90}};
}

void printTable(const ClickSummary& p, const ClickSummary& g, int cap) {
  // A peer that did not run (--no-grabcut) shows "-".
  const auto cell = [&](double pv, double gv, bool percent, int precision) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(precision) << std::setw(10)
       << (percent ? 100 * pv : pv);
    if (g.n == 0) {
      os << std::setw(10) << "-";
    } else {
      os << std::setw(10) << (percent ? 100 * gv : gv);
    }
    return os.str();
  };
  const auto label = [](const char* text) {
    std::ostringstream os;
    os << std::left << std::setw(22) << text;
    return os.str();
  };
  std::cout << "pats clicks: " << p.n << " objects, NoC capped at " << cap << " clicks\n"
            << label("") << std::setw(10) << "PaTS" << std::setw(10) << "GrabCut" << "\n"
            << label("  mean IoU, 1 tap") << cell(p.iou1, g.iou1, false, 3) << "\n"
            << label("  IoU >= 0.85, 1 tap %") << cell(p.share1_85, g.share1_85, true, 1) << "\n"
            << label("  NoC@85") << cell(p.noc85, g.noc85, false, 2) << "\n"
            << label("  NoC@90") << cell(p.noc90, g.noc90, false, 2) << "\n";
}

void writeCsv(const std::string& path, const std::vector<Row>& rows, int cap) {
  std::ostringstream out;
  out << "object,pats_iou1,pats_noc85,pats_noc90,pats_clicks,pats_actions,"
         "grabcut_iou1,grabcut_noc85,grabcut_noc90\n";
  for (const Row& r : rows) {
    std::string actions;
    for (const std::string& a : r.pats.actions) actions += (actions.empty() ? "" : " ") + a;
    out << r.object << ',' << r.pats.firstIou() << ','
        << r.pats.clicksToReach(session::kIou85, cap) << ','
        << r.pats.clicksToReach(session::kIou90, cap) << ',' << r.pats.iou.size() << ','
        << actions << ',' << r.grabcut.firstIou() << ','
        << r.grabcut.clicksToReach(session::kIou85, cap) << ','
        << r.grabcut.clicksToReach(session::kIou90, cap) << '\n';
  }
  writeFile(path, out.str());  // FileError names the path and the reason
}

/// An image and its ground truth `<gt>/<stem>.png`; nullopt (with an error line) when unusable.
std::optional<Scene> imageScene(const fs::path& image, const std::string& gtDir,
                                std::vector<std::string>& errors) {
  const fs::path gtPath = fs::path(gtDir) / (image.stem().string() + kGtExtension);
  if (!fs::exists(gtPath)) {
    errors.push_back(image.string() + ": no ground truth " + gtPath.string());
    return std::nullopt;
  }
  Scene s;
  s.name = image.filename().string();
  s.image = readImageOrNote(image, cv::IMREAD_COLOR, errors);
  if (s.image.empty()) return std::nullopt;
  const cv::Mat gt = readImageOrNote(gtPath, cv::IMREAD_GRAYSCALE, errors);
  if (gt.empty()) return std::nullopt;
  if (gt.size() != s.image.size()) {
    errors.push_back(gtPath.string() + ": the mask's size differs from the image's");
    return std::nullopt;
  }
  cv::Mat1b truth = gt >= kGtThreshold;
  if (cv::countNonZero(truth) == 0) {
    errors.push_back(gtPath.string() + ": the mask has no object pixel");
    return std::nullopt;
  }
  s.objects.emplace_back(s.name, std::move(truth));
  return s;
}

/// Every labelled object of an mOSD cloud.
std::optional<Scene> cloudScene(const std::string& path, std::vector<std::string>& errors) {
  try {
    const session::LabelledScene scene =
        session::labelledSceneFromCloud(common::readPcd(path), path);
    Scene s;
    s.name = fs::path(path).filename().string();
    s.image = scene.image;
    for (int k : scene.objects) s.objects.emplace_back(s.name + "#" + std::to_string(k),
                                                       scene.objectMask(k));
    if (s.objects.empty()) {
      errors.push_back(path + ": no labelled object");
      return std::nullopt;
    }
    return s;
  } catch (const common::PcdError& e) {
    errors.push_back(e.what());
    return std::nullopt;
  }
}

int runClicks(const ClicksArgs& a) {
  if (a.images.empty() && a.pcds.empty())
    throw CLI::ValidationError("pats clicks", "give --images DIR --gt DIR and/or --pcd FILE...");
  const vision::SegmenterOptions options =
      a.variant.empty() ? vision::SegmenterOptions{} : vision::variantByName(a.variant).options;
  session::ClickOptions clickOptions;
  clickOptions.maxClicks = a.maxClicks;
  clickOptions.maxPlanClicks = a.planClicks;
  clickOptions.useScaleLadder = a.ladder;
  const session::SimulatedOperator op(clickOptions);

  std::vector<std::string> errors;
  std::vector<fs::path> images;
  if (!a.images.empty()) {
    if (!fs::is_directory(a.gt)) errors.push_back(a.gt + ": not a folder of ground-truth masks");
    else images = collectImages({a.images}, errors);
  }
  std::size_t total = images.size() + a.pcds.size();
  if (a.limit > 0) total = std::min<std::size_t>(total, static_cast<std::size_t>(a.limit));

  std::vector<Row> rows;
  std::vector<ClickTrace> patsTraces, grabcutTraces;
  Progress progress("clicks", total);
  for (std::size_t i = 0; i < total; ++i) {
    const bool isImage = i < images.size();
    std::optional<Scene> scene = isImage ? imageScene(images[i], a.gt, errors)
                                         : cloudScene(a.pcds[i - images.size()], errors);
    progress.step();
    if (!scene) continue;
    try {
      vision::Segmentation seg = vision::segment(scene->image, options);
      const auto snapshot =
          session::makeSnapshot(0, scene->image, std::move(seg.tree), std::move(seg.saliency));
      for (const auto& [name, truth] : scene->objects) {
        Row row{name, op.onPats(snapshot, truth),
                a.noGrabCut ? ClickTrace{} : op.onGrabCut(scene->image, truth)};
        patsTraces.push_back(row.pats);
        if (!a.noGrabCut) grabcutTraces.push_back(row.grabcut);
        rows.push_back(std::move(row));
      }
    } catch (const std::exception& e) {
      errors.push_back(scene->name + ": " + e.what());
    }
  }

  const ClickSummary p = session::summarize(patsTraces, a.maxClicks);
  const ClickSummary g = session::summarize(grabcutTraces, a.maxClicks);
  if (a.json) {
    const nlohmann::ordered_json j{{"n", p.n},
                                   {"pats", toJson(p)},
                                   {"grabcut", a.noGrabCut ? nlohmann::ordered_json() : toJson(g)}};
    std::cout << j.dump() << "\n";
  } else {
    printTable(p, g, a.maxClicks);
  }
  // A CSV that cannot be written ends the command with its one line (main: exit 2).
  if (!a.csv.empty()) writeCsv(a.csv, rows, a.maxClicks);
  if (rows.empty() && errors.empty()) errors.push_back("no object to segment");
  return reportErrors(errors, rows.size());
}

}  // namespace

void addClicksCommand(CLI::App& app) {
  auto args = std::make_shared<ClicksArgs>();
  CLI::App* cmd = app.add_subcommand(
      "clicks",
      "One-tap benchmark: a simulated operator taps until IoU >= 0.85 / 0.90 on PaTS and on "
      "GrabCut (same protocol); prints mean IoU after one tap, share >= 0.85, NoC@85, NoC@90");
  CLI::Option* images =
      cmd->add_option("--images", args->images, "Folder of images (jpg, png, ...)");
  CLI::Option* gt = cmd->add_option(
      "--gt", args->gt, "Folder of ground-truth masks <stem>.png (>= 128 = object)");
  images->needs(gt);
  gt->needs(images);
  cmd->add_option("--pcd", args->pcds,
                  "Organized labelled clouds (mOSD): every object label/10 = k >= 2 is a target")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json,
                "Print {\"n\", \"pats\": {iou1, share1_85, noc85, noc90}, \"grabcut\": {...}}");
  cmd->add_flag("--no-grabcut", args->noGrabCut,
                "Skip the GrabCut peer (quick runs; its column and JSON entry are empty)");
  cmd->add_option("--max-clicks", args->maxClicks, "Click cap of NoC (the protocol's is 20)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--plan-clicks", args->planClicks,
                  "Longest PaTS refinement plan (a tap plus presses of down) the operator tries")
      ->check(CLI::Range(1, 100));
  cmd->add_flag("--ladder", args->ladder,
                "Let the PaTS operator also use the tree browser (one tap jumps to any scale)");
  cmd->add_option("--limit", args->limit, "Use only the first N inputs (images, then clouds)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--variant", args->variant, "Segmenter variant (default: the measured best)");
  cmd->add_option("--csv", args->csv, "Write per-object figures to this CSV file");
  cmd->callback([args] {
    const int rc = runClicks(*args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace pats::cli
