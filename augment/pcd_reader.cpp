#include "augment/pcd_reader.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "augment/input_error.h"

namespace augment {
namespace {

// Checks every data token of an ASCII body: exactly `fields` numbers per line, `points` lines.
void validateAsciiBody(const std::filesystem::path& path, size_t data_idx, size_t points,
                       size_t values_per_point) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(data_idx));
  std::string line;
  size_t line_no = 0;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream tokens(line);
    std::string token;
    size_t count = 0;
    while (tokens >> token) {
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0')
        throw InputError(
            path, "point " + std::to_string(line_no) + ": \"" + token + "\" is not a number");
      if (!std::isfinite(v))
        throw InputError(path, "point " + std::to_string(line_no) + " has a non-finite value");
      ++count;
    }
    if (count != values_per_point)
      throw InputError(path, "point " + std::to_string(line_no) + " has " + std::to_string(count) +
                                 " values, expected " + std::to_string(values_per_point));
    ++line_no;
  }
  if (line_no != points)
    throw InputError(path, "has " + std::to_string(line_no) + " data lines, header says " +
                               std::to_string(points) + " points");
}

}  // namespace

Points readPcdPoints(const std::filesystem::path& path, int expected_points) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw InputError(path, "PCD file not found (" + path.string() + ")");
  const auto file_size = std::filesystem::file_size(path, ec);
  if (ec || file_size == 0) throw InputError(path, "PCD file is empty");

  // PCL prints its own diagnostics to stderr; ours are the one-line errors below.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCDReader reader;
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  // PCL throws std::out_of_range on some malformed headers (found by tests/fuzz).
  int header_status = -1;
  try {
    header_status =
        reader.readHeader(path.string(), header, origin, orientation, version, data_type, data_idx);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("not a valid PCD file (") + e.what() + ")");
  }
  if (header_status < 0) throw InputError(path, "not a valid PCD file (unreadable header)");
  bool has[3] = {false, false, false};
  size_t values_per_point = 0;
  for (const auto& field : header.fields) {
    values_per_point += field.count;
    for (int a = 0; a < 3; ++a) has[a] = has[a] || field.name == std::string(1, "xyz"[a]);
  }
  if (!has[0] || !has[1] || !has[2]) throw InputError(path, "PCD file lacks x, y, z fields");
  const size_t points = static_cast<size_t>(header.width) * header.height;
  if (points == 0) throw InputError(path, "PCD file has no points");
  if (expected_points >= 0 && points != static_cast<size_t>(expected_points))
    throw InputError(path, "has " + std::to_string(points) + " points, expected " +
                               std::to_string(expected_points));
  if (data_idx > file_size) throw InputError(path, "PCD body is missing");
  if (data_type == 0) {
    validateAsciiBody(path, data_idx, points, values_per_point);
  } else if (data_type == 1) {
    if (file_size < data_idx + points * header.point_step)
      throw InputError(path, "PCD binary body is truncated");
  } else {
    // binary_compressed: the body starts with compressed/uncompressed sizes that PCL checks.
    if (file_size < data_idx + 8) throw InputError(path, "PCD compressed body is truncated");
  }

  pcl::PointCloud<pcl::PointXYZ> cloud;
  int read_status = -1;
  try {
    read_status = reader.read(path.string(), cloud);
  } catch (const std::exception& e) {
    throw InputError(path, std::string("PCD body could not be read (") + e.what() + ")");
  }
  if (read_status < 0 || cloud.size() != points)
    throw InputError(path, "PCD body could not be read");
  Points out;
  out.reserve(points);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(path, "point " + std::to_string(i) + " has a non-finite coordinate");
    out.emplace_back(p.x, p.y, p.z);
  }
  return out;
}

}  // namespace augment
