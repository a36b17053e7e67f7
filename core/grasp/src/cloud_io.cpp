#include "pats/grasp/cloud_io.hpp"

namespace pats::grasp {

OrganizedCloud fromCommonCloud(const common::OrganizedCloud& cloud, const std::string& name) {
  if (cloud.height <= 1)
    throw CloudIoError(name + ": the cloud is not organized (height " +
                       std::to_string(cloud.height) + "); an image-shaped cloud is needed");
  const std::size_t n = cloud.size();
  if (cloud.points.size() != n || (!cloud.rgb.empty() && cloud.rgb.size() != n) ||
      (!cloud.labels.empty() && cloud.labels.size() != n))
    throw CloudIoError(name + ": the cloud's channels do not hold width x height points");
  OrganizedCloud out;
  out.width = cloud.width;
  out.height = cloud.height;
  out.points.reserve(n);
  for (const common::CloudPoint& p : cloud.points) out.points.emplace_back(p.x, p.y, p.z);
  out.rgb = cloud.rgb;
  out.labels = cloud.labels;
  return out;
}

OrganizedCloud loadOrganizedPcd(const std::string& path) {
  return fromCommonCloud(common::readPcd(path), path);
}

}  // namespace pats::grasp
