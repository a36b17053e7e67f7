#include "pats/comms/image_conversion.hpp"

#include <opencv2/core.hpp>

#include <cstring>
#include <string>

#include "pats/comms/dds_error.hpp"

namespace pats::comms {

namespace {
struct EncodingInfo {
  std::string_view name;
  int cv_type;
};
constexpr EncodingInfo kEncodings[] = {
    {encoding::kRgb8, CV_8UC3},   {encoding::kBgr8, CV_8UC3},  {encoding::kMono8, CV_8UC1},
    {encoding::kMono16, CV_16UC1}, {encoding::k16UC1, CV_16UC1}, {encoding::k32FC1, CV_32FC1},
};

std::string typeName(int cv_type) { return cv::typeToString(cv_type); }
}  // namespace

int cvTypeOfEncoding(std::string_view encoding) {
  for (const auto& e : kEncodings) {
    if (e.name == encoding) return e.cv_type;
  }
  throw MessageError("unsupported image encoding '" + std::string(encoding) +
                     "' (expected rgb8, bgr8, mono8, mono16, 16UC1 or 32FC1)");
}

Message<msg::Image> toImageMsg(const cv::Mat& image, std::string_view encoding,
                               Clock::time_point stamp, std::string_view frame_id) {
  const int type = cvTypeOfEncoding(encoding);
  if (image.dims > 2) throw MessageError("toImageMsg: Mat has more than 2 dimensions");
  if (image.type() != type) {
    throw MessageError("toImageMsg: Mat of type " + typeName(image.type()) +
                       " does not match encoding '" + std::string(encoding) + "' (" +
                       typeName(type) + ")");
  }
  Message<msg::Image> out;
  setHeader(out->header_, stamp, frame_id);
  out->height_ = static_cast<std::uint32_t>(image.rows);
  out->width_ = static_cast<std::uint32_t>(image.cols);
  assignString(out->encoding_, encoding);
  out->is_bigendian_ = 0;
  const std::size_t row_bytes = static_cast<std::size_t>(image.cols) * image.elemSize();
  out->step_ = static_cast<std::uint32_t>(row_bytes);
  resizeSequence(out->data_, row_bytes * static_cast<std::size_t>(image.rows));
  for (int r = 0; r < image.rows; ++r) {
    std::memcpy(out->data_._buffer + static_cast<std::size_t>(r) * row_bytes, image.ptr(r),
                row_bytes);
  }
  return out;
}

void validateImage(const msg::Image& image) {
  const std::string_view enc = viewString(image.encoding_);
  const int type = cvTypeOfEncoding(enc);
  const std::size_t channel_bytes = CV_ELEM_SIZE1(type);
  const std::size_t pixel_bytes = CV_ELEM_SIZE(type);
  if (image.is_bigendian_ != 0 && channel_bytes > 1) {
    throw MessageError("big-endian " + std::string(enc) + " image is not supported");
  }
  const std::uint64_t min_step = static_cast<std::uint64_t>(image.width_) * pixel_bytes;
  if (image.step_ < min_step) {
    throw MessageError("image step " + std::to_string(image.step_) + " is smaller than width " +
                       std::to_string(image.width_) + " x " + std::to_string(pixel_bytes) +
                       " bytes per pixel (" + std::string(enc) + ")");
  }
  if (image.step_ % channel_bytes != 0) {
    throw MessageError("image step " + std::to_string(image.step_) +
                       " is not a multiple of the channel size " + std::to_string(channel_bytes));
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(image.step_) * image.height_;
  if (image.data_._length != expected) {
    throw MessageError("image data has " + std::to_string(image.data_._length) +
                       " bytes, step x height = " + std::to_string(expected));
  }
  if (image.height_ > static_cast<std::uint32_t>(INT32_MAX) ||
      image.width_ > static_cast<std::uint32_t>(INT32_MAX)) {
    throw MessageError("image dimensions too large");
  }
}

cv::Mat viewImage(const msg::Image& image) {
  validateImage(image);
  const int type = cvTypeOfEncoding(viewString(image.encoding_));
  if (image.height_ == 0 || image.width_ == 0) return cv::Mat(0, 0, type);
  // cv::Mat wants a mutable pointer; the view is handed out as read-only by contract.
  return cv::Mat(static_cast<int>(image.height_), static_cast<int>(image.width_), type,
                 const_cast<std::uint8_t*>(image.data_._buffer), image.step_);
}

cv::Mat toMat(const msg::Image& image) { return viewImage(image).clone(); }

}  // namespace pats::comms
