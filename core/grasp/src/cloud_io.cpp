#include "pats/grasp/cloud_io.hpp"

#include <cstring>
#include <optional>

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

namespace pats::grasp {

namespace {

struct FieldSlot {
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;
};

std::optional<FieldSlot> findField(const pcl::PCLPointCloud2& blob, const std::string& name) {
  for (const auto& field : blob.fields) {
    if (field.name == name && field.count >= 1) return FieldSlot{field.offset, field.datatype};
  }
  return std::nullopt;
}

bool isFourByte(std::uint8_t datatype) {
  return datatype == pcl::PCLPointField::FLOAT32 || datatype == pcl::PCLPointField::UINT32 ||
         datatype == pcl::PCLPointField::INT32;
}

template <class T>
T readAt(const std::uint8_t* base, std::uint32_t offset) {
  T value;
  std::memcpy(&value, base + offset, sizeof(T));
  return value;
}

}  // namespace

OrganizedCloud loadOrganizedPcd(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // Check the header first: PCDReader::read crashes on files that are not PCD at all.
  {
    pcl::PCLPointCloud2 header;
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, dataType = 0;
    unsigned int dataIndex = 0;
    if (reader.readHeader(path, header, origin, orientation, version, dataType, dataIndex) != 0 ||
        header.width == 0 || header.height == 0 || header.fields.empty())
      throw CloudIoError("cannot read point cloud '" + path + "': not a PCD file with points");
  }
  if (reader.read(path, blob) != 0) throw CloudIoError("cannot read point cloud '" + path + "'");
  if (blob.height <= 1) {
    throw CloudIoError("point cloud '" + path + "' is not organized (height " +
                       std::to_string(blob.height) + "); an image-shaped cloud is needed");
  }
  const auto x = findField(blob, "x");
  const auto y = findField(blob, "y");
  const auto z = findField(blob, "z");
  for (const auto& f : {x, y, z}) {
    if (!f || f->datatype != pcl::PCLPointField::FLOAT32)
      throw CloudIoError("point cloud '" + path + "' has no float32 x, y, z fields");
  }
  auto colour = findField(blob, "rgba");
  if (!colour) colour = findField(blob, "rgb");
  auto label = findField(blob, "label");
  if (colour && !isFourByte(colour->datatype)) colour.reset();
  if (label && !isFourByte(label->datatype)) label.reset();

  OrganizedCloud cloud;
  cloud.width = static_cast<int>(blob.width);
  cloud.height = static_cast<int>(blob.height);
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  if (blob.data.size() < n * blob.point_step)
    throw CloudIoError("point cloud '" + path + "' is truncated");
  cloud.points.resize(n);
  if (colour) cloud.rgb.resize(n);
  if (label) cloud.labels.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* base = blob.data.data() + i * blob.point_step;
    cloud.points[i] = Eigen::Vector3f(readAt<float>(base, x->offset), readAt<float>(base, y->offset),
                                      readAt<float>(base, z->offset));
    if (colour) cloud.rgb[i] = readAt<std::uint32_t>(base, colour->offset) & 0x00FFFFFFu;
    if (label) cloud.labels[i] = readAt<std::uint32_t>(base, label->offset);
  }
  return cloud;
}

}  // namespace pats::grasp
