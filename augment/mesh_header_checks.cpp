// The header checks of mesh_header_checks.h. They read a file's first 64 KiB and mirror how
// assimp 5.2 parses each header, so what they accept is what assimp then reads.
#include "augment/mesh_header_checks.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

#include "augment/assimp_numbers.h"
#include "augment/ply_counts.h"
#include "core/input_error.h"

namespace augment {
namespace {

constexpr size_t kHeadBytes = 64 * 1024;

std::string lowercaseExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// Whether some line of `head` is the token end_header (after spaces or tabs, before a space, tab,
// CR or the line's end), the way assimp's PLY header parser matches it.
bool hasEndHeaderLine(const std::string& head) {
  for (size_t pos = 0; pos < head.size();) {
    const size_t eol = std::min(head.find('\n', pos), head.size());
    const size_t b = head.find_first_not_of(" \t", pos);
    if (b < eol && head.compare(b, 10, "end_header") == 0) {
      const char next = b + 10 < head.size() ? head[b + 10] : '\n';
      if (next == '\n' || next == '\r' || next == ' ' || next == '\t') return true;
    }
    pos = eol + 1;
  }
  return false;
}

// assimp 5.2's PLY reader never returns on a header without an end_header line
// (ply_without_end_header, and ply_end_header_not_a_token, whose "pend_header" a substring search
// took for one), so a PLY file (by extension or by its "ply" magic, as assimp decides) must show
// one first.
void checkPlyHeader(const std::filesystem::path& path, const std::string& head) {
  const bool ply = lowercaseExtension(path) == ".ply" || head.rfind("ply", 0) == 0;
  if (!ply) return;
  if (!hasEndHeaderLine(head)) {
    throw core::InputError(path, "PLY header has no end_header (within its first 64 KiB)");
  }
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  checkPlyCounts(path, bytes);
}

// A cursor over an OFF header that moves the way assimp's OFF reader does: tokens are separated by
// spaces and line ends, a line starting with '#' is a comment, and numbers are read as unsigned
// 32-bit decimals that wrap around (assimp's strtoul10), since the wrapped value is what it
// allocates.
struct OffCursor {
  const std::string& text;
  size_t at = 0;

  void nextToken() {
    for (;;) {
      while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
      if (at >= text.size() || text[at] != '#') return;
      while (at < text.size() && text[at] != '\n') ++at;
    }
  }
  bool consume(const char* word) {
    const size_t n = std::char_traits<char>::length(word);
    if (text.compare(at, n, word) != 0) return false;
    at += n;
    return true;
  }
  uint32_t number() { return assimpUnsigned(text, at); }
};

// assimp 5.2's OFF reader allocates the vertex and face arrays its header declares before it
// reads a line of them (off_declares_3e9_faces asked for 53 GB), so both counts must fit in the
// file: every vertex and every face takes at least two bytes, a digit and a separator.
void checkOffCounts(const std::filesystem::path& path, const std::string& head,
                    uintmax_t file_bytes) {
  OffCursor c{head};
  c.nextToken();
  const size_t start = c.at;
  c.consume("ST");
  c.consume("C");
  c.consume("N");
  c.consume("4");
  const bool has_dimension = c.consume("n");
  const bool has_magic = c.consume("OFF");
  if (!has_magic) c.at = start;  // assimp reads a header-less file's counts from its first token
  if (!has_magic && lowercaseExtension(path) != ".off") return;
  c.nextToken();
  if (has_magic && has_dimension) {
    c.number();
    c.nextToken();
  }
  const uint32_t vertices = c.number();
  c.nextToken();
  const uint32_t faces = c.number();
  const uintmax_t most = file_bytes / 2;
  if (vertices > most || faces > most) {
    throw core::InputError(path, "OFF header declares " + std::to_string(vertices) +
                                     " vertices and " + std::to_string(faces) +
                                     " faces, more than its " + std::to_string(file_bytes) +
                                     " bytes can hold");
  }
}

}  // namespace

void checkMeshHeader(const std::filesystem::path& path) {
  std::error_code ec;
  const uintmax_t file_bytes = std::filesystem::file_size(path, ec);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (ec || f == nullptr) {
    if (f != nullptr) std::fclose(f);
    return;  // assimp reports it
  }
  std::string head(kHeadBytes, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::fclose(f);
  checkPlyHeader(path, head);
  checkOffCounts(path, head, file_bytes);
}

}  // namespace augment
