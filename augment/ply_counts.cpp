#include "augment/ply_counts.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <optional>
#include <sstream>
#include <vector>

#include "augment/assimp_numbers.h"
#include "core/input_error.h"

namespace augment {
namespace {

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

struct PlyProperty {
  bool list = false;
  int count_bytes = 0;  // a list's length type
  int value_bytes = 0;  // the value type (each entry of a list)
};

struct PlyElement {
  std::string name;
  uint32_t count = 0;  // as assimp reads it: 32 bits, wrapping
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  size_t body = 0;  // offset of the first byte after end_header's line
};

std::optional<int> typeBytes(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
      type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return std::nullopt;
}

// A header line as it may appear in a one-line error: at most 40 characters, unprintable ones as
// '?'.
std::string shown(const std::string& line) {
  std::string out;
  for (const char c : line.substr(0, 40))
    out.push_back(std::isprint(static_cast<unsigned char>(c)) ? c : '?');
  return line.size() > 40 ? out + "..." : out;
}

bool allDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The header. Every line must be one of the PLY header's (ply, format, comment, obj_info, element,
// property, end_header) with known types: on a malformed line assimp 5.2 reads on in its own way,
// and a garbled header corrupted its heap (regressions/mesh/ply_garbled_header_corrupts_assimp).
PlyHeader readHeader(const std::filesystem::path& path, const std::string& bytes) {
  PlyHeader h;
  std::istringstream in(bytes);
  std::string line;
  int number = 0;
  const auto fail = [&](const std::string& why) {
    throw core::InputError(
        path, "PLY header line " + std::to_string(number) + " ('" + shown(line) + "') " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (number == 1) {
      if (word != "ply") fail("is not 'ply'");
    } else if (word == "end_header") {
      h.body = static_cast<size_t>(in.tellg() == -1 ? bytes.size() : size_t(in.tellg()));
      return h;
    } else if (word == "comment" || word == "obj_info") {
    } else if (word == "format") {
      std::string format;
      words >> format;
      if (format == "ascii")
        h.format = PlyFormat::kAscii;
      else if (format == "binary_little_endian")
        h.format = PlyFormat::kBinaryLittle;
      else if (format == "binary_big_endian")
        h.format = PlyFormat::kBinaryBig;
      else
        fail("names no PLY format");
    } else if (word == "element") {
      std::string count;
      PlyElement e;
      if (!(words >> e.name >> count) || !allDigits(count)) fail("is not 'element NAME COUNT'");
      size_t at = 0;
      e.count = assimpUnsigned(count, at);
      h.elements.push_back(e);
    } else if (word == "property") {
      if (h.elements.empty()) fail("comes before any element");
      std::string type, name;
      words >> type;
      PlyProperty p;
      if (type == "list") {
        std::string count_type, value_type;
        words >> count_type >> value_type >> name;
        const auto c = typeBytes(count_type), v = typeBytes(value_type);
        if (!c || !v || name.empty()) fail("is not 'property list TYPE TYPE NAME' of known types");
        p = {true, *c, *v};
      } else {
        const auto v = typeBytes(type);
        words >> name;
        if (!v || name.empty()) fail("is not 'property TYPE NAME' of a known type");
        p = {false, 0, *v};
      }
      h.elements.back().properties.push_back(p);
    } else {
      fail("is not a PLY header line");
    }
  }
  fail("ends the file before end_header");
  return h;
}

// Reads values of the body in order, as ASCII tokens or binary numbers.
class BodyReader {
 public:
  BodyReader(const std::string& bytes, const PlyHeader& h)
      : bytes_(bytes), at_(h.body), format_(h.format) {}
  size_t remaining() const { return bytes_.size() - at_; }
  bool done() const { return at_ >= bytes_.size(); }
  // A list length (read as an unsigned number), or nothing at the end of the body.
  std::optional<uint64_t> count(int type_bytes) {
    if (format_ == PlyFormat::kAscii) {
      const std::optional<std::string> token = nextToken();
      if (!token) return std::nullopt;
      uint64_t value = 0;
      for (const char c : *token) {
        if (c < '0' || c > '9') break;
        value = std::min<uint64_t>(value * 10 + static_cast<uint64_t>(c - '0'), uint64_t(1) << 40);
      }
      return value;
    }
    if (remaining() < static_cast<size_t>(type_bytes)) return std::nullopt;
    uint64_t value = 0;
    for (int b = 0; b < type_bytes; ++b) {
      const int i = format_ == PlyFormat::kBinaryLittle ? type_bytes - 1 - b : b;
      value = (value << 8) | static_cast<unsigned char>(bytes_[at_ + static_cast<size_t>(i)]);
    }
    at_ += static_cast<size_t>(type_bytes);
    return value;
  }
  // Skips `n` values of `type_bytes` each; false at the end of the body.
  bool skip(uint64_t n, int type_bytes) {
    if (format_ != PlyFormat::kAscii) {
      if (n * static_cast<uint64_t>(type_bytes) > remaining()) return false;
      at_ += static_cast<size_t>(n) * static_cast<size_t>(type_bytes);
      return true;
    }
    for (uint64_t i = 0; i < n; ++i)
      if (!nextToken()) return false;
    return true;
  }
  // The least bytes one value takes.
  uint64_t leastBytes(int type_bytes) const {
    return format_ == PlyFormat::kAscii ? 2 : static_cast<uint64_t>(type_bytes);
  }

 private:
  std::optional<std::string> nextToken() {
    while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
    if (at_ >= bytes_.size()) return std::nullopt;
    const size_t start = at_;
    while (at_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
    return bytes_.substr(start, at_ - start);
  }
  const std::string& bytes_;
  size_t at_;
  PlyFormat format_;
};

}  // namespace

void checkPlyCounts(const std::filesystem::path& path, const std::string& bytes) {
  const std::optional<PlyHeader> header = readHeader(path, bytes);
  const uint64_t body = bytes.size() - std::min(bytes.size(), header->body);
  BodyReader reader(bytes, *header);
  for (const PlyElement& e : header->elements) {
    uint64_t least = 0;  // bytes one instance takes at least
    for (const PlyProperty& p : e.properties)
      least += reader.leastBytes(p.list ? p.count_bytes : p.value_bytes);
    if (least > 0 && e.count > body / least) {
      throw core::InputError(path, "PLY element '" + e.name + "' declares " +
                                       std::to_string(e.count) + " entries, more than the file's " +
                                       std::to_string(body) + " body bytes can hold");
    }
    for (uint32_t i = 0; i < e.count && !reader.done(); ++i) {
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          if (!reader.skip(1, p.value_bytes)) return;
          continue;
        }
        const std::optional<uint64_t> n = reader.count(p.count_bytes);
        if (!n) return;
        // assimp keeps a list's length in its declared type: a longer one overran its buffer.
        if (p.count_bytes < 8 && *n >= (uint64_t(1) << (8 * p.count_bytes))) {
          throw core::InputError(
              path, "PLY element '" + e.name + "' " + std::to_string(i) + " declares a list of " +
                        std::to_string(*n) + " values, more than its " +
                        std::to_string(p.count_bytes) + "-byte length type holds");
        }
        if (*n > reader.remaining() / reader.leastBytes(p.value_bytes)) {
          throw core::InputError(path, "PLY element '" + e.name + "' " + std::to_string(i) +
                                           " declares a list of " + std::to_string(*n) +
                                           " values, more than the rest of the file can hold");
        }
        if (!reader.skip(*n, p.value_bytes)) return;
      }
    }
  }
}

}  // namespace augment
