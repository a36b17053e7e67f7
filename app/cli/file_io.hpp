#pragma once
/// \file
/// \brief Reading images and writing results for the commands, with the checks OpenCV's
/// imread / imwrite leave out: a size limit read from the file's header before anything is
/// decoded, truncated PNG and JPEG files refused (libjpeg only warns and returns a partly grey
/// image), and every write checked to the last byte (a full disk is an error, not exit 0).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pats::cli {

/// \brief An image that cannot be read or a result that cannot be written; the message is one
/// line that starts with the path.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Images larger than this are refused before decoding (a 50 MP RGB image takes 150 MB;
/// segmenting one takes about 20 times that).
inline constexpr std::int64_t kMaxImagePixels = 50'000'000;
/// \brief Image files larger than this are refused before reading.
inline constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t{1} << 30;

/// \brief Width and height from the header of a PNG, JPEG, BMP, PNM, TIFF or WebP file held in
/// `bytes`; nullopt for another format or a header too short to say.
[[nodiscard]] std::optional<cv::Size> imageHeaderSize(std::span<const std::uint8_t> bytes);

/// \brief Why the PNG or JPEG in `bytes` is incomplete (no IEND chunk, no end-of-image marker,
/// a chunk or segment reaching past the end); empty when it is complete or another format.
[[nodiscard]] std::string imageTruncation(std::span<const std::uint8_t> bytes);

/// \brief Reads and decodes an image (`flags` as cv::imread's). Throws FileError: cannot open,
/// more than kMaxImagePixels, truncated, not decodable.
[[nodiscard]] cv::Mat readImage(const std::filesystem::path& path, int flags);

/// \brief readImage for the batch commands: an empty image when it fails, its line appended to
/// `errors`.
[[nodiscard]] cv::Mat readImageOrNote(const std::filesystem::path& path, int flags,
                                      std::vector<std::string>& errors);

/// \brief Writes `bytes` to `path` (created or truncated), checking every write and the close.
/// On failure a partly written regular file is removed and FileError names the path and the
/// system's reason ("No space left on device").
void writeFile(const std::filesystem::path& path, std::span<const std::uint8_t> bytes);
void writeFile(const std::filesystem::path& path, const std::string& text);

/// \brief Encodes `image` in the format of the path's extension (PNG without one) and writes it
/// with writeFile.
void writeImage(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace pats::cli
