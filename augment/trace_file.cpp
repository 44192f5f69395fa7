#include "augment/trace_file.h"

#include <zlib.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/input_error.h"

namespace augment {

static_assert(std::endian::native == std::endian::little, "trace.bin is written in host order");

namespace {

constexpr std::string_view kMagic = "AUGTRACE";
constexpr std::uint32_t kMaxHeader = 1 << 16;
constexpr std::uint64_t kMaxRows = 1ull << 28;  // steps; augmentations up to 2^20
// zlib's deflate cannot shrink data by more than about 1032:1, so a stream that claims more is
// refused before anything is allocated for it.
constexpr std::uint64_t kMaxInflation = 1100;

enum class Per { kAugmentation, kStep };
struct Column {
  const char* name;
  const char* dtype;
  int item;   // bytes per value
  int width;  // values per row
  Per per;
};
constexpr std::array<Column, 9> kColumns = {{
    {"steps", "<u4", 4, 1, Per::kAugmentation},
    {"target_R", "<f8", 8, 9, Per::kAugmentation},
    {"target_t", "<f8", 8, 3, Per::kAugmentation},
    {"outer", "<u2", 2, 1, Per::kStep},
    {"inner", "<u2", 2, 1, Per::kStep},
    {"phase", "|u1", 1, 1, Per::kStep},
    {"R", "<f8", 8, 9, Per::kStep},
    {"t", "<f8", 8, 3, Per::kStep},
    {"step_size", "<f8", 8, 1, Per::kStep},
}};

nlohmann::json shapeOf(const Column& c, std::uint64_t rows) {
  if (c.width == 1) return {rows};
  if (c.width == 3) return {rows, 3};
  return {rows, 3, 3};
}

std::uint64_t rowsOf(const Column& c, std::uint64_t augmentations, std::uint64_t steps) {
  return c.per == Per::kAugmentation ? augmentations : steps;
}

// Column values as raw bytes, row after row.
class ColumnBytes {
 public:
  explicit ColumnBytes(int item) : item_(item) {}
  template <typename T>
  void put(T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    bytes_.append(raw, sizeof(T));
  }
  void putRotation(const Eigen::Matrix3d& R) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) put(R(i, j));
  }
  void putVector(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) put(v[i]);
  }
  // Byte k of value v goes to k × count + v.
  std::string shuffled() const {
    const size_t count = bytes_.size() / item_;
    std::string out(bytes_.size(), '\0');
    for (size_t v = 0; v < count; ++v)
      for (int k = 0; k < item_; ++k) out[k * count + v] = bytes_[v * item_ + k];
    return out;
  }

 private:
  int item_;
  std::string bytes_;
};

// Reads the unshuffled values of one column.
class ColumnReader {
 public:
  ColumnReader(const unsigned char* shuffled, size_t count) : data_(shuffled), count_(count) {}
  // T must be the column's type (its size is the column's item size).
  template <typename T>
  T get(size_t v) const {
    unsigned char raw[sizeof(T)];
    for (size_t k = 0; k < sizeof(T); ++k) raw[k] = data_[k * count_ + v];
    T value;
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }
  Eigen::Matrix3d rotation(size_t row) const {
    Eigen::Matrix3d R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = get<double>(9 * row + 3 * i + j);
    return R;
  }
  Eigen::Vector3d vector(size_t row) const {
    return {get<double>(3 * row), get<double>(3 * row + 1), get<double>(3 * row + 2)};
  }

 private:
  const unsigned char* data_;
  size_t count_;
};

[[noreturn]] void failTrace(const std::filesystem::path& file, const std::string& problem) {
  throw core::InputError(file, problem);
}

std::uint16_t narrow16(int value, const char* what) {
  if (value < 0 || value > 0xffff)
    throw std::logic_error(std::string("trace step ") + what + " does not fit u16");
  return static_cast<std::uint16_t>(value);
}

}  // namespace

std::string encodeTraceFile(const std::vector<TraceSource>& sources) {
  std::uint64_t steps = 0;
  for (const TraceSource& r : sources) steps += r.trace->steps.size();
  std::vector<ColumnBytes> columns;
  for (const Column& c : kColumns) columns.emplace_back(c.item);
  for (const TraceSource& r : sources) {
    columns[0].put(static_cast<std::uint32_t>(r.trace->steps.size()));
    columns[1].putRotation(r.target->R);
    columns[2].putVector(r.target->t);
    for (size_t k = 0; k < r.trace->steps.size(); ++k) {
      const TraceStep& s = r.trace->steps[k];
      if (s.iteration != static_cast<int>(k))
        throw std::logic_error("trace step " + std::to_string(k) + " has iteration " +
                               std::to_string(s.iteration));
      columns[3].put(narrow16(s.outer, "outer"));
      columns[4].put(narrow16(s.inner, "inner"));
      columns[5].put(static_cast<std::uint8_t>(s.phase));
      columns[6].putRotation(s.X.R);
      columns[7].putVector(s.X.t);
      columns[8].put(s.step_size);
    }
  }
  nlohmann::json list = nlohmann::json::array();
  std::string body;
  for (size_t i = 0; i < kColumns.size(); ++i) {
    const Column& c = kColumns[i];
    list.push_back({{"name", c.name},
                    {"dtype", c.dtype},
                    {"shape", shapeOf(c, rowsOf(c, sources.size(), steps))}});
    body += columns[i].shuffled();
  }
  const std::string header = nlohmann::json{
      {"format", kTraceFileFormat},
      {"version", kTraceFileVersion},
      {"augmentations", sources.size()},
      {"steps", steps},
      {"columns", list}}.dump();
  uLongf packed_size = compressBound(body.size());
  std::string packed(packed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                reinterpret_cast<const Bytef*>(body.data()), body.size(), 6) != Z_OK) {
    throw std::runtime_error("trace.bin: zlib could not compress the trace");
  }
  packed.resize(packed_size);
  std::string out(kMagic);
  const auto header_size = static_cast<std::uint32_t>(header.size());
  char size_bytes[4];
  std::memcpy(size_bytes, &header_size, 4);
  out.append(size_bytes, 4);
  out += header;
  out += packed;
  return out;
}

std::vector<TraceRecord> decodeTraceFile(const std::string& bytes,
                                         const std::filesystem::path& file) {
  if (bytes.size() < kMagic.size() + 4 || bytes.compare(0, kMagic.size(), kMagic) != 0)
    failTrace(file, "is not an augscope trace (it does not start with AUGTRACE)");
  std::uint32_t header_size = 0;
  std::memcpy(&header_size, bytes.data() + kMagic.size(), 4);
  const size_t body_start = kMagic.size() + 4 + static_cast<size_t>(header_size);
  if (header_size > kMaxHeader || body_start > bytes.size())
    failTrace(file, "declares a header of " + std::to_string(header_size) +
                        " bytes, the file has " + std::to_string(bytes.size()));
  const nlohmann::json header = nlohmann::json::parse(bytes.begin() + kMagic.size() + 4,
                                                      bytes.begin() + body_start, nullptr, false);
  const auto format = header.is_object() ? header.find("format") : header.end();
  if (!header.is_object() || format == header.end() || !format->is_string() ||
      format->get<std::string>() != kTraceFileFormat)
    failTrace(file, std::string("has no header of format ") + kTraceFileFormat);
  if (!header.contains("version") || header["version"] != kTraceFileVersion)
    failTrace(file,
              "is of another version than " + std::to_string(kTraceFileVersion) +
                  " (written by another augscope; re-run the augmentation to write it again)");
  auto count = [&](const char* key) -> std::uint64_t {
    const auto it = header.find(key);
    if (it == header.end() || !it->is_number_unsigned() || it->get<std::uint64_t>() > kMaxRows)
      failTrace(file, std::string("header key '") + key + "' is not a count up to 2^28");
    return it->get<std::uint64_t>();
  };
  const std::uint64_t augmentations = count("augmentations"), steps = count("steps");
  if (augmentations > (1u << 20))
    failTrace(file, "declares " + std::to_string(augmentations) + " augmentations, more than 2^20");
  nlohmann::json expected = nlohmann::json::array();
  std::uint64_t body_size = 0;
  for (const Column& c : kColumns) {
    const std::uint64_t rows = rowsOf(c, augmentations, steps);
    expected.push_back({{"name", c.name}, {"dtype", c.dtype}, {"shape", shapeOf(c, rows)}});
    body_size += rows * c.width * c.item;
  }
  if (!header.contains("columns") || header["columns"] != expected)
    failTrace(
        file,
        "has columns other than version 1's (steps, target_R, target_t, outer, inner, phase, R, "
        "t, step_size with the shapes its counts give)");
  const size_t packed_size = bytes.size() - body_start;
  if (body_size > kMaxInflation * packed_size + 1024)
    failTrace(file, "declares " + std::to_string(body_size) + " bytes of columns, more than its " +
                        std::to_string(packed_size) + " compressed bytes can hold");
  std::string body(body_size, '\0');
  uLongf inflated = body_size;
  const int z = uncompress(reinterpret_cast<Bytef*>(body.data()), &inflated,
                           reinterpret_cast<const Bytef*>(bytes.data() + body_start), packed_size);
  if (z != Z_OK || inflated != body_size)
    failTrace(file, "has a column stream that does not inflate to the " +
                        std::to_string(body_size) + " bytes its header declares");

  std::vector<ColumnReader> columns;
  const auto* at = reinterpret_cast<const unsigned char*>(body.data());
  for (const Column& c : kColumns) {
    const size_t values = rowsOf(c, augmentations, steps) * c.width;
    columns.emplace_back(at, values);
    at += values * c.item;
  }
  auto rotation = [&](const ColumnReader& column, size_t row, const std::string& what) {
    const Eigen::Matrix3d R = column.rotation(row);
    if (!R.allFinite() || !((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9) ||
        !(R.determinant() > 0))
      failTrace(file, what + " is not a rotation");
    return R;
  };
  auto vector = [&](const ColumnReader& column, size_t row, const std::string& what) {
    const Eigen::Vector3d v = column.vector(row);
    if (!v.allFinite()) failTrace(file, what + " is not finite");
    return v;
  };

  std::vector<TraceRecord> records(augmentations);
  std::uint64_t row = 0;
  for (size_t a = 0; a < augmentations; ++a) {
    const std::string who = "augmentation " + std::to_string(a);
    const std::uint32_t n = columns[0].get<std::uint32_t>(a);
    if (n > steps - row)
      failTrace(file, who + " has " + std::to_string(n) + " steps, beyond the file's " +
                          std::to_string(steps));
    records[a].target.R = rotation(columns[1], a, who + "'s target");
    records[a].target.t = vector(columns[2], a, who + "'s target");
    for (std::uint32_t k = 0; k < n; ++k, ++row) {
      const std::string step = who + " step " + std::to_string(k);
      TraceStep s;
      s.iteration = static_cast<int>(k);
      s.outer = columns[3].get<std::uint16_t>(row);
      s.inner = columns[4].get<std::uint16_t>(row);
      const std::uint8_t phase = columns[5].get<std::uint8_t>(row);
      if (phase > static_cast<std::uint8_t>(TracePhase::kCheck))
        failTrace(file, step + " has phase " + std::to_string(phase) + ", expected 0..3");
      s.phase = static_cast<TracePhase>(phase);
      s.X.R = rotation(columns[6], row, step);
      s.X.t = vector(columns[7], row, step);
      s.step_size = columns[8].get<double>(row);
      if (!std::isfinite(s.step_size))
        failTrace(file, step + " has a step size that is not finite");
      records[a].trace.steps.push_back(std::move(s));
    }
  }
  if (row != steps)
    failTrace(file,
              "has " + std::to_string(steps) + " steps, its augmentations " + std::to_string(row));
  return records;
}

}  // namespace augment
