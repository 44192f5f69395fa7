#include "augment/pcd_reader.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "augment/pcd_module.h"
#include "core/input_error.h"
#include "core/module_loader.h"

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
      // Compared with the token's end, not its first NUL: PCL would read "0.5\0\0" as 0.5.
      if (end == token.c_str() || end != token.c_str() + token.size())
        throw core::InputError(
            path, "point " + std::to_string(line_no) + ": \"" + token + "\" is not a number");
      if (!std::isfinite(v))
        throw core::InputError(path,
                               "point " + std::to_string(line_no) + " has a non-finite value");
      ++count;
    }
    if (count != values_per_point)
      throw core::InputError(path, "point " + std::to_string(line_no) + " has " +
                                       std::to_string(count) + " values, expected " +
                                       std::to_string(values_per_point));
    ++line_no;
  }
  if (line_no != points)
    throw core::InputError(path, "has " + std::to_string(line_no) + " data lines, header says " +
                                     std::to_string(points) + " points");
}

bool startsWith(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

// PCL's readHeader sizes the cloud's buffer on its POINTS line as points * point step, the step
// summed in int from SIZE and COUNT, all read unchecked: "SIZE 4 47777...7 4 4" asked ASan for
// 50 GiB on a 500-byte file (found by tests/fuzz: regressions/pcd/huge_field_size). So before PCL
// sees the file, its header lines are read here the way PCL reads them (whitespace-split, keyword
// matched by prefix, up to the DATA line): SIZE values must be 1, 2, 4 or 8, COUNT values 1 to
// kMaxCount, WIDTH, HEIGHT and POINTS plain unsigned 32-bit integers, and the largest buffer PCL
// can size from them at most kMaxBodyRatio times the file (binary: 1, ASCII: at most 4, since a
// value takes 2 bytes of text or more and 8 bytes or less; binary_compressed: LZF expands at
// most ~88 times).
constexpr size_t kMaxCount = 1 << 16;
constexpr size_t kMaxBodyRatio = 100;

void preflightHeader(const std::filesystem::path& path, size_t file_size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  size_t fields = 0, points = 0, sum_sizes = 0, sum_steps = 0;
  std::vector<size_t> sizes;
  while (std::getline(in, line)) {
    std::istringstream tokens(line);
    std::string key, token;
    if (!(tokens >> key) || startsWith(key, "#")) continue;
    // PCL reads on past a DATA line as long as the lines are header lines ("DATA x" followed by
    // "SIZE 555555554 ..." was sized by the SIZE: found by tests/fuzz, regressions/pcd/
    // header_after_data); the first other line ends its header, and this one.
    if (startsWith(key, "DATA") || startsWith(key, "VERSION") || startsWith(key, "TYPE") ||
        startsWith(key, "VIEWPOINT"))
      continue;
    std::vector<size_t> values;
    auto readValues = [&](size_t lo, size_t hi) {
      while (tokens >> token) {
        const bool digits =
            token.size() <= 10 && token.find_first_not_of("0123456789") == std::string::npos;
        const unsigned long long v = digits ? std::strtoull(token.c_str(), nullptr, 10) : 0;
        if (!digits || v < lo || v > hi)
          throw core::InputError(path, "PCD header " + key.substr(0, 16) + ": \"" +
                                           token.substr(0, 16) + "\" is not a whole number from " +
                                           std::to_string(lo) + " to " + std::to_string(hi));
        values.push_back(static_cast<size_t>(v));
      }
    };
    if (startsWith(key, "FIELDS") || startsWith(key, "COLUMNS")) {
      while (tokens >> token) ++fields;
    } else if (startsWith(key, "SIZE")) {
      readValues(1, 8);
      for (const size_t v : values)
        if (v != 1 && v != 2 && v != 4 && v != 8)
          throw core::InputError(path,
                                 "PCD header SIZE " + std::to_string(v) + " is not 1, 2, 4 or 8");
      sizes = values;
      sum_sizes = 0;
      for (const size_t v : values) sum_sizes += v;
    } else if (startsWith(key, "COUNT")) {
      readValues(1, kMaxCount);
      sum_steps = 0;
      for (size_t i = 0; i < values.size() && i < sizes.size(); ++i)
        sum_steps += values[i] * sizes[i];
    } else if (startsWith(key, "WIDTH") || startsWith(key, "HEIGHT") || startsWith(key, "POINTS")) {
      readValues(0, 0xffffffffu);
      if (values.size() != 1)
        throw core::InputError(path, "PCD header " + key.substr(0, 16) + " needs one value");
      if (startsWith(key, "POINTS")) points = std::max(points, values[0]);
    } else {
      break;
    }
  }
  // The largest point step PCL can hold when it reads POINTS: from FIELDS, SIZE or COUNT.
  const size_t step = std::max({4 * fields, sum_sizes, sum_steps, size_t{1}});
  if (points > kMaxBodyRatio * file_size / step)
    throw core::InputError(path, "PCD header says " + std::to_string(points) + " points of " +
                                     std::to_string(step) + " bytes, more than a file of " +
                                     std::to_string(file_size) + " bytes holds");
}

// PCL's readHeader takes each field's offset from SIZE and COUNT but its type from TYPE (float when
// absent), and its body readers and PointXYZ conversion trust both: "SIZE 4 0 0" gives y and z
// offset 4 in a 4-byte point, and the copy of z writes and reads past the cloud's buffer (found by
// tests/fuzz: regressions/pcd/field_size_disagrees_with_type). So every field's offset must be
// the sum of count * size-of-type of the fields before it, the point step their total, and x, y,
// z single floats (PCL fills a PointXYZ coordinate of another type silently with 0).
void validateFields(const std::filesystem::path& path, const pcl::PCLPointCloud2& header) {
  size_t offset = 0;
  for (const auto& field : header.fields) {
    const int size = pcl::getFieldSize(field.datatype);
    if (size == 0 || field.count < 1)
      throw core::InputError(path,
                             "PCD field \"" + field.name + "\" has an invalid SIZE, TYPE or COUNT");
    if (field.offset != offset)
      throw core::InputError(path, "PCD field \"" + field.name + "\": SIZE disagrees with TYPE");
    offset += static_cast<size_t>(field.count) * static_cast<size_t>(size);
    const bool coordinate = field.name == "x" || field.name == "y" || field.name == "z";
    if (coordinate && (field.datatype != pcl::PCLPointField::FLOAT32 || field.count != 1))
      throw core::InputError(path,
                             "PCD field \"" + field.name + "\" must be TYPE F, SIZE 4, COUNT 1");
  }
  if (offset != header.point_step)
    throw core::InputError(path, "PCD point size " + std::to_string(header.point_step) +
                                     " disagrees with its fields (" + std::to_string(offset) +
                                     " bytes)");
}

}  // namespace

Points readPcdPoints(const std::filesystem::path& path, int expected_points) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw core::InputError(path, "PCD file not found (" + path.string() + ")");
  const auto file_size = std::filesystem::file_size(path, ec);
  if (ec || file_size == 0) throw core::InputError(path, "PCD file is empty");

  preflightHeader(path, file_size);
  // PCL prints its own diagnostics to stderr; ours are the one-line errors below.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 header;
  int data_type = 0;
  unsigned int data_idx = 0;
  // PCL throws std::out_of_range on some malformed headers (found by tests/fuzz).
  int header_status = -1;
  try {
    header_status = core::moduleFunction<ReadPcdHeader>(kPcdModule, kReadPcdHeader)(
        path.string(), header, data_type, data_idx);
  } catch (const std::exception& e) {
    throw core::InputError(path, std::string("not a valid PCD file (") + e.what() + ")");
  }
  if (header_status < 0) throw core::InputError(path, "not a valid PCD file (unreadable header)");
  bool has[3] = {false, false, false};
  size_t values_per_point = 0;
  for (const auto& field : header.fields) {
    values_per_point += field.count;
    for (int a = 0; a < 3; ++a) has[a] = has[a] || field.name == std::string(1, "xyz"[a]);
  }
  if (!has[0] || !has[1] || !has[2]) throw core::InputError(path, "PCD file lacks x, y, z fields");
  validateFields(path, header);
  const size_t points = static_cast<size_t>(header.width) * header.height;
  if (points == 0) throw core::InputError(path, "PCD file has no points");
  if (expected_points >= 0 && points != static_cast<size_t>(expected_points))
    throw core::InputError(path, "has " + std::to_string(points) + " points, expected " +
                                     std::to_string(expected_points));
  if (data_idx > file_size) throw core::InputError(path, "PCD body is missing");
  if (data_type == 0) {
    validateAsciiBody(path, data_idx, points, values_per_point);
  } else if (data_type == 1) {
    if ((file_size - data_idx) / header.point_step < points)
      throw core::InputError(path, "PCD binary body is truncated");
  } else {
    // binary_compressed: the body starts with compressed/uncompressed sizes that PCL checks.
    if (file_size < data_idx + 8) throw core::InputError(path, "PCD compressed body is truncated");
  }

  pcl::PointCloud<pcl::PointXYZ> cloud;
  int read_status = -1;
  try {
    read_status = core::moduleFunction<ReadPcdXyz>(kPcdModule, kReadPcdXyz)(path.string(), cloud);
  } catch (const std::exception& e) {
    throw core::InputError(path, std::string("PCD body could not be read (") + e.what() + ")");
  }
  if (read_status < 0 || cloud.size() != points)
    throw core::InputError(path, "PCD body could not be read");
  Points out;
  out.reserve(points);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw core::InputError(path, "point " + std::to_string(i) + " has a non-finite coordinate");
    out.emplace_back(p.x, p.y, p.z);
  }
  return out;
}

}  // namespace augment
