#include "input_files.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>

namespace pats::cli {

namespace fs = std::filesystem;

bool isImageFile(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static const char* kExt[] = {".jpg",  ".jpeg", ".png", ".bmp", ".tif",
                               ".tiff", ".ppm",  ".pgm", ".webp"};
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* e) { return ext == e; });
}

std::vector<fs::path> collectImages(const std::vector<std::string>& inputs,
                                    std::vector<std::string>& errors) {
  std::vector<fs::path> out;
  for (const std::string& in : inputs) {
    std::error_code ec;
    const fs::path p(in);
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> found;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        if (e.is_regular_file() && isImageFile(e.path())) found.push_back(e.path());
      }
      if (found.empty()) errors.push_back(in + ": folder holds no image file");
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(p, ec)) {
      out.push_back(p);
    } else {
      errors.push_back(in + ": no such file or folder");
    }
  }
  return out;
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
  if (tty_ && total_ > 0) std::fprintf(stderr, "\n");
}

void Progress::step() {
  ++done_;
  if (!tty_ || total_ == 0) return;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(kWidth * done_ / total_);
  std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu", label_.c_str(), filled,
               "##############################", kWidth - filled, "", done_, total_);
  std::fflush(stderr);
}

int reportErrors(const std::vector<std::string>& errors, std::size_t processed) {
  for (const std::string& e : errors) std::cerr << "pats: " << e << "\n";
  if (errors.empty()) return 0;
  std::cerr << "pats: " << errors.size() << " input(s) failed, " << processed << " processed\n";
  return 1;
}

}  // namespace pats::cli
