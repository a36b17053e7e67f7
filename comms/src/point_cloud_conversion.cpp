#include "pats/comms/point_cloud_conversion.hpp"

#include <cstring>
#include <optional>
#include <string>

#include "pats/comms/dds_error.hpp"

namespace pats::comms {

namespace {
constexpr std::uint32_t kOffsetX = 0;
constexpr std::uint32_t kOffsetY = 4;
constexpr std::uint32_t kOffsetZ = 8;
constexpr std::uint32_t kOffsetRgb = 16;
constexpr std::uint8_t kFloat32 = sensor_msgs_msg_dds__PointField_Constants_FLOAT32_;
constexpr std::uint8_t kUint32 = sensor_msgs_msg_dds__PointField_Constants_UINT32_;

void setField(msg::PointField& field, std::string_view name, std::uint32_t offset) {
  assignString(field.name_, name);
  field.offset_ = offset;
  field.datatype_ = kFloat32;
  field.count_ = 1;
}

const msg::PointField* findField(const msg::PointCloud2& cloud, std::string_view name) {
  for (const auto& f : viewSequence(cloud.fields_)) {
    if (viewString(f.name_) == name) return &f;
  }
  return nullptr;
}

std::uint32_t requireFloatField(const msg::PointCloud2& cloud, std::string_view name) {
  const msg::PointField* f = findField(cloud, name);
  if (f == nullptr) throw MessageError("PointCloud2 has no '" + std::string(name) + "' field");
  if (f->datatype_ != kFloat32 || f->count_ != 1) {
    throw MessageError("PointCloud2 field '" + std::string(name) +
                       "' is not a single FLOAT32 (datatype " + std::to_string(f->datatype_) +
                       ", count " + std::to_string(f->count_) + ")");
  }
  if (static_cast<std::uint64_t>(f->offset_) + 4 > cloud.point_step_) {
    throw MessageError("PointCloud2 field '" + std::string(name) + "' at offset " +
                       std::to_string(f->offset_) + " lies outside point_step " +
                       std::to_string(cloud.point_step_));
  }
  return f->offset_;
}

std::optional<std::uint32_t> colourOffset(const msg::PointCloud2& cloud) {
  const msg::PointField* f = findField(cloud, "rgb");
  if (f == nullptr) f = findField(cloud, "rgba");
  if (f == nullptr) return std::nullopt;
  if ((f->datatype_ != kFloat32 && f->datatype_ != kUint32) || f->count_ != 1) {
    throw MessageError("PointCloud2 colour field '" + std::string(viewString(f->name_)) +
                       "' is not a single FLOAT32/UINT32");
  }
  if (static_cast<std::uint64_t>(f->offset_) + 4 > cloud.point_step_) {
    throw MessageError("PointCloud2 colour field lies outside point_step");
  }
  return f->offset_;
}
}  // namespace

Message<msg::PointCloud2> toPointCloud2(const CloudView& cloud, Clock::time_point stamp,
                                        std::string_view frame_id) {
  const std::uint64_t points = static_cast<std::uint64_t>(cloud.width) * cloud.height;
  if (cloud.xyz.size() != 3 * points) {
    throw MessageError("toPointCloud2: xyz has " + std::to_string(cloud.xyz.size()) +
                       " floats, expected 3 x " + std::to_string(points));
  }
  const bool colour = !cloud.rgb.empty();
  if (colour && cloud.rgb.size() != points) {
    throw MessageError("toPointCloud2: rgb has " + std::to_string(cloud.rgb.size()) +
                       " values, expected " + std::to_string(points));
  }
  Message<msg::PointCloud2> out;
  setHeader(out->header_, stamp, frame_id);
  out->height_ = cloud.height;
  out->width_ = cloud.width;
  allocateStructSequence(out->fields_, colour ? 4 : 3);
  setField(out->fields_._buffer[0], "x", kOffsetX);
  setField(out->fields_._buffer[1], "y", kOffsetY);
  setField(out->fields_._buffer[2], "z", kOffsetZ);
  if (colour) setField(out->fields_._buffer[3], "rgb", kOffsetRgb);
  out->is_bigendian_ = false;
  out->point_step_ = kCloudPointStep;
  out->row_step_ = kCloudPointStep * cloud.width;
  out->is_dense_ = false;
  resizeSequence(out->data_, points * kCloudPointStep);
  std::uint8_t* dst = out->data_._buffer;
  for (std::uint64_t i = 0; i < points; ++i, dst += kCloudPointStep) {
    std::memcpy(dst + kOffsetX, &cloud.xyz[3 * i], 3 * sizeof(float));
    if (colour) std::memcpy(dst + kOffsetRgb, &cloud.rgb[i], sizeof(std::uint32_t));
  }
  return out;
}

void validatePointCloud2(const msg::PointCloud2& cloud) {
  if (cloud.is_bigendian_) throw MessageError("big-endian PointCloud2 is not supported");
  if (cloud.point_step_ == 0) throw MessageError("PointCloud2 point_step is 0");
  const std::uint64_t min_row = static_cast<std::uint64_t>(cloud.width_) * cloud.point_step_;
  if (cloud.row_step_ < min_row) {
    throw MessageError("PointCloud2 row_step " + std::to_string(cloud.row_step_) +
                       " is smaller than width x point_step = " + std::to_string(min_row));
  }
  const std::uint64_t expected = static_cast<std::uint64_t>(cloud.row_step_) * cloud.height_;
  if (cloud.data_._length != expected) {
    throw MessageError("PointCloud2 data has " + std::to_string(cloud.data_._length) +
                       " bytes, row_step x height = " + std::to_string(expected) +
                       " (width " + std::to_string(cloud.width_) + ", height " +
                       std::to_string(cloud.height_) + ", point_step " +
                       std::to_string(cloud.point_step_) + ")");
  }
  requireFloatField(cloud, "x");
  requireFloatField(cloud, "y");
  requireFloatField(cloud, "z");
  (void)colourOffset(cloud);
}

OrganizedCloud fromPointCloud2(const msg::PointCloud2& cloud) {
  validatePointCloud2(cloud);
  const std::uint32_t ox = requireFloatField(cloud, "x");
  const std::uint32_t oy = requireFloatField(cloud, "y");
  const std::uint32_t oz = requireFloatField(cloud, "z");
  const std::optional<std::uint32_t> orgb = colourOffset(cloud);
  OrganizedCloud out;
  out.width = cloud.width_;
  out.height = cloud.height_;
  const std::size_t points = static_cast<std::size_t>(cloud.width_) * cloud.height_;
  out.xyz.resize(3 * points);
  if (orgb) out.rgb.resize(points);
  std::size_t i = 0;
  for (std::uint32_t r = 0; r < cloud.height_; ++r) {
    const std::uint8_t* row = cloud.data_._buffer + static_cast<std::size_t>(r) * cloud.row_step_;
    for (std::uint32_t c = 0; c < cloud.width_; ++c, ++i) {
      const std::uint8_t* p = row + static_cast<std::size_t>(c) * cloud.point_step_;
      std::memcpy(&out.xyz[3 * i + 0], p + ox, sizeof(float));
      std::memcpy(&out.xyz[3 * i + 1], p + oy, sizeof(float));
      std::memcpy(&out.xyz[3 * i + 2], p + oz, sizeof(float));
      if (orgb) std::memcpy(&out.rgb[i], p + *orgb, sizeof(std::uint32_t));
    }
  }
  return out;
}

}  // namespace pats::comms
