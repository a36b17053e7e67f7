#include "image_maps.hpp"

#include <iostream>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "file_io.hpp"
#include "input_files.hpp"

namespace pats::cli {

namespace fs = std::filesystem;

namespace {
constexpr int kSheetTileHeight = 160;  ///< pixels per tile in the contact sheet
constexpr int kSheetColumns = 3;       ///< image|map pairs per row
constexpr int kSheetGap = 4;
constexpr std::size_t kSheetMaxPairs = 24;
constexpr int kExitUsage = 2;  ///< nothing or not everything could be written
}  // namespace

cv::Mat contactSheet(const std::vector<std::pair<cv::Mat, cv::Mat>>& pairs) {
  std::vector<cv::Mat> rows;
  std::vector<cv::Mat> row;
  auto tile = [](const cv::Mat& m) {
    cv::Mat bgr = m.channels() == 1 ? cv::Mat() : m;
    if (m.channels() == 1) cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
    cv::Mat out;
    const double s = static_cast<double>(kSheetTileHeight) / bgr.rows;
    cv::resize(bgr, out, cv::Size(std::max(1, static_cast<int>(bgr.cols * s)), kSheetTileHeight), 0,
               0, cv::INTER_AREA);
    return out;
  };
  const cv::Mat gap(kSheetTileHeight, kSheetGap, CV_8UC3, cv::Scalar(255, 255, 255));
  int widest = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    row.push_back(tile(pairs[i].first));
    row.push_back(tile(pairs[i].second));
    row.push_back(gap);
    row.push_back(gap);
    if (row.size() == 4 * kSheetColumns || i + 1 == pairs.size()) {
      cv::Mat r;
      cv::hconcat(row, r);
      widest = std::max(widest, r.cols);
      rows.push_back(r);
      row.clear();
    }
  }
  if (rows.empty()) return {};
  std::vector<cv::Mat> padded;
  for (cv::Mat& r : rows) {
    cv::Mat p;
    cv::copyMakeBorder(r, p, 0, kSheetGap, 0, widest - r.cols, cv::BORDER_CONSTANT,
                       cv::Scalar(255, 255, 255));
    padded.push_back(p);
  }
  cv::Mat sheet;
  cv::vconcat(padded, sheet);
  return sheet;
}

fs::path mapPath(const fs::path& outDir, const fs::path& input) {
  return outDir / (input.stem().string() + ".png");
}

std::string outputCollisions(const std::vector<fs::path>& inputs, const fs::path& outDir) {
  std::map<fs::path, fs::path> writer;  // output → the first input writing it
  std::string out;
  for (const fs::path& f : inputs) {
    const fs::path target = mapPath(outDir, f);
    std::error_code ec;
    if (fs::equivalent(f, target, ec)) {
      out += "pats: " + f.string() + ": its map " + target.string() +
             " would overwrite it; choose another --out\n";
      continue;
    }
    const auto [it, fresh] = writer.emplace(target, f);
    if (!fresh)
      out += "pats: " + it->second.string() + " and " + f.string() + " would both write " +
             target.string() + "; rename one or run them with different --out\n";
  }
  return out;
}

int runMapJob(const MapJob& job) {
  std::vector<std::string> errors;
  const std::vector<fs::path> files = collectImages(job.inputs, errors);
  if (const std::string clash = outputCollisions(files, job.outDir); !clash.empty()) {
    std::cerr << clash;
    return kExitUsage;
  }
  std::error_code ec;
  fs::create_directories(job.outDir, ec);
  if (ec) {
    std::cerr << "pats: cannot create " << job.outDir << ": " << ec.message() << "\n";
    return kExitUsage;
  }
  std::vector<std::pair<cv::Mat, cv::Mat>> sheetPairs;
  std::size_t done = 0;
  Progress progress(job.label, files.size());
  try {
    for (const fs::path& f : files) {
      progress.step();
      const cv::Mat img = readImageOrNote(f, cv::IMREAD_UNCHANGED, errors);
      if (img.empty()) continue;
      cv::Mat1b map;
      try {
        const pats::vision::Segmentation s = pats::vision::segment(img, job.options);
        map = job.render(s);
      } catch (const std::exception& e) {
        errors.push_back(f.string() + ": " + e.what());
        continue;
      }
      // A write that fails (full disk, no permission) would fail for the next map too: stop.
      writeImage(mapPath(job.outDir, f), map);
      ++done;
      if (!job.sheet.empty() && sheetPairs.size() < kSheetMaxPairs) {
        sheetPairs.emplace_back(pats::vision::toBgr8(img), map);
      }
    }
    if (!job.sheet.empty() && !sheetPairs.empty()) writeImage(job.sheet, contactSheet(sheetPairs));
  } catch (const FileError& e) {
    std::cerr << "pats: " << e.what() << "\n";
    return kExitUsage;
  }
  if (files.empty() && errors.empty()) errors.push_back("no input image");
  return reportErrors(errors, done);
}

}  // namespace pats::cli
