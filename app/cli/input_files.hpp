#pragma once
/// \file
/// \brief Shared plumbing of the batch commands: collecting inputs, reporting bad ones,
/// a progress bar on a terminal.

#include <filesystem>
#include <string>
#include <vector>

namespace pats::cli {

/// Image files named on the command line: a file as is, a folder by its image files (sorted,
/// not recursive). Missing paths and empty folders are reported through `errors` and skipped.
std::vector<std::filesystem::path> collectImages(const std::vector<std::string>& inputs,
                                                 std::vector<std::string>& errors);

/// True for the extensions OpenCV reads (jpg, jpeg, png, bmp, tif, tiff, ppm, pgm, webp).
bool isImageFile(const std::filesystem::path& p);

/// A one-line progress bar on stderr, drawn only when stderr is a terminal.
class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  void step();

 private:
  std::string label_;
  std::size_t total_, done_ = 0;
  bool tty_;
};

/// Prints the collected error lines to stderr ("pats: <line>") and returns the process exit
/// code: 0 when there were none, 1 otherwise (with a closing count line).
int reportErrors(const std::vector<std::string>& errors, std::size_t processed);

}  // namespace pats::cli
