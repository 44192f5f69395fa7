// libaugscope_pcd.so: PCL's PCD reader (augment/pcd_module.h).
#include <pcl/io/pcd_io.h>

#include <type_traits>

#include "augment/pcd_module.h"

extern "C" int augscope_read_pcd_header(const std::string& file, pcl::PCLPointCloud2& header,
                                        int& data_type, unsigned int& data_start) {
  static_assert(std::is_same_v<decltype(augscope_read_pcd_header), augment::ReadPcdHeader>);
  pcl::PCDReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  return reader.readHeader(file, header, origin, orientation, version, data_type, data_start);
}

extern "C" int augscope_read_pcd_xyz(const std::string& file,
                                     pcl::PointCloud<pcl::PointXYZ>& cloud) {
  static_assert(std::is_same_v<decltype(augscope_read_pcd_xyz), augment::ReadPcdXyz>);
  pcl::PCDReader reader;
  return reader.read(file, cloud);
}
