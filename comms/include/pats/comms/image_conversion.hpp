#pragma once
/// \file
/// \brief cv::Mat ↔ sensor_msgs/Image for rgb8, bgr8, mono8, mono16, 16UC1 and 32FC1.
///
/// Channel order is kept as the encoding says: an `rgb8` message becomes an RGB-ordered
/// CV_8UC3 Mat (OpenCV's usual order is BGR; convert with cv::cvtColor if needed). Data are
/// host (little-endian) byte order; big-endian multi-byte images are rejected.

#include <opencv2/core/mat.hpp>

#include <chrono>
#include <string_view>

#include "pats/comms/message.hpp"
#include "pats/comms/time_conversion.hpp"

namespace pats::comms {

/// \brief Image encodings pats converts (sensor_msgs/image_encodings names).
namespace encoding {
inline constexpr std::string_view kRgb8 = "rgb8";
inline constexpr std::string_view kBgr8 = "bgr8";
inline constexpr std::string_view kMono8 = "mono8";
inline constexpr std::string_view kMono16 = "mono16";
inline constexpr std::string_view k16UC1 = "16UC1";  ///< depth in millimetres
inline constexpr std::string_view k32FC1 = "32FC1";  ///< depth in metres
}  // namespace encoding

/// \brief OpenCV type (CV_8UC3, ...) of an encoding. \throws MessageError if unknown.
int cvTypeOfEncoding(std::string_view encoding);

/// \brief A message holding a copy of `image`, tightly packed (step = width · pixel size).
/// \throws MessageError if the Mat's type does not match `encoding` or the encoding is unknown.
Message<msg::Image> toImageMsg(const cv::Mat& image, std::string_view encoding,
                               Clock::time_point stamp, std::string_view frame_id);

/// \brief Checks an Image message: known encoding, little-endian (multi-byte), step ≥ width ·
/// pixel size and a multiple of the channel size, data length = step · height.
/// \throws MessageError with the reason.
void validateImage(const msg::Image& image);

/// \brief A Mat viewing the message's pixels (no copy; valid while `image` lives and is not
/// modified). \throws MessageError if validateImage fails.
cv::Mat viewImage(const msg::Image& image);

/// \brief A Mat owning a copy of the message's pixels. \throws MessageError.
cv::Mat toMat(const msg::Image& image);

}  // namespace pats::comms
