// The PCD module's interface (augment/modules/pcd_module.cpp, libaugscope_pcd.so): PCL's PCD
// reader, whose library brings VTK and OpenNI. pcd_reader.h checks the file around these calls.
#pragma once

#include <pcl/PCLPointCloud2.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>

namespace augment {

// pcl::PCDReader::readHeader: the fields, the body's format (0 ASCII, 1 binary, 2 compressed) and
// where it starts. Returns PCL's status (negative: unreadable); PCL may also throw.
using ReadPcdHeader = int(const std::string& file, pcl::PCLPointCloud2& header, int& data_type,
                          unsigned int& data_start);
// pcl::PCDReader::read into x, y, z. Returns PCL's status; PCL may also throw.
using ReadPcdXyz = int(const std::string& file, pcl::PointCloud<pcl::PointXYZ>& cloud);

inline constexpr const char* kPcdModule = "augscope_pcd";
inline constexpr const char* kReadPcdHeader = "augscope_read_pcd_header";
inline constexpr const char* kReadPcdXyz = "augscope_read_pcd_xyz";

}  // namespace augment
