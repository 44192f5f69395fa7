#include "augment/json_reader.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/input_error.h"

namespace augment {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw core::InputError(path, "file not found (" + path.string() + ")");
  if (std::filesystem::is_directory(path, ec))
    throw core::InputError(path, "is a directory, expected a JSON file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::InputError(path, "cannot open: " + std::string(std::strerror(errno)));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw core::InputError(path, "file is empty");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's message starts with "[json.exception.parse_error.101] parse error at line 3, ...".
    std::string what = e.what();
    const size_t pos = what.find("parse error");
    throw core::InputError(
        path, "malformed JSON: " + (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::exception& e) {
    // E.g. out_of_range.406 "number overflow parsing '1E999'" (found by tests/fuzz).
    throw core::InputError(path, std::string("malformed JSON: ") + e.what());
  }
}

void JsonReader::fail(const std::string& problem) const {
  throw core::InputError(*file_,
                         (path_.empty() ? std::string("top level") : path_) + " " + problem);
}

const char* JsonReader::typeName() const {
  return node_->type_name();
}

bool JsonReader::has(const std::string& key) const {
  return node_->is_object() && node_->contains(key);
}

JsonReader JsonReader::at(const std::string& key) const {
  const std::string child = path_.empty() ? key : path_ + "." + key;
  if (!node_->is_object()) fail(std::string("is ") + typeName() + ", expected an object");
  auto it = node_->find(key);
  if (it == node_->end()) throw core::InputError(*file_, child + " is missing (required)");
  return JsonReader(*it, *file_, child);
}

void JsonReader::allowOnly(std::initializer_list<const char*> keys) const {
  allowOnly(std::vector<std::string>(keys.begin(), keys.end()));
}

void JsonReader::allowOnly(const std::vector<std::string>& keys) const {
  if (!node_->is_object()) fail(std::string("is ") + typeName() + ", expected an object");
  for (const auto& [key, value] : node_->items()) {
    bool known = false;
    for (const std::string& k : keys) known = known || key == k;
    if (!known) {
      std::string list;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
      throw core::InputError(*file_, (path_.empty() ? key : path_ + "." + key) +
                                         " is an unknown key (expected one of: " + list + ")");
    }
  }
}

size_t JsonReader::size() const {
  if (!node_->is_array()) fail(std::string("is ") + typeName() + ", expected an array");
  return node_->size();
}

JsonReader JsonReader::operator[](size_t i) const {
  if (!node_->is_array()) fail(std::string("is ") + typeName() + ", expected an array");
  if (i >= node_->size())
    fail("has " + std::to_string(node_->size()) + " entries, index " + std::to_string(i) +
         " requested");
  return JsonReader((*node_)[i], *file_, path_ + "[" + std::to_string(i) + "]");
}

double JsonReader::number() const {
  if (!node_->is_number()) fail(std::string("is ") + typeName() + ", expected a number");
  const double v = node_->get<double>();
  if (!std::isfinite(v)) fail("is not a finite number");
  return v;
}

double JsonReader::positive() const {
  const double v = number();
  if (!(v > 0)) fail("is " + std::to_string(v) + ", expected a positive number");
  return v;
}

int JsonReader::integer() const {
  if (!node_->is_number_integer()) fail(std::string("is ") + typeName() + ", expected an integer");
  const auto v = node_->get<int64_t>();
  if (v < -2147483647LL || v > 2147483647LL) fail("is out of the integer range");
  return static_cast<int>(v);
}

bool JsonReader::boolean() const {
  if (!node_->is_boolean()) fail(std::string("is ") + typeName() + ", expected true or false");
  return node_->get<bool>();
}

std::string JsonReader::string() const {
  if (!node_->is_string()) fail(std::string("is ") + typeName() + ", expected a string");
  return node_->get<std::string>();
}

std::vector<double> JsonReader::numbers() const {
  const size_t n = size();
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = (*this)[i].number();
  return out;
}

Eigen::Vector3d JsonReader::vec3() const {
  const size_t n = size();
  if (n != 3) fail("has " + std::to_string(n) + " values, expected 3");
  return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
}

Eigen::Vector3f JsonReader::color() const {
  if (node_->is_string()) {
    const std::string s = string();
    unsigned r = 0, g = 0, b = 0;
    char tail = 0;
    if (s.size() != 7 || std::sscanf(s.c_str(), "#%2x%2x%2x%c", &r, &g, &b, &tail) != 3)
      fail("is \"" + s + "\", expected a color \"#rrggbb\" or [r,g,b] in [0,1]");
    return Eigen::Vector3f(r / 255.f, g / 255.f, b / 255.f);
  }
  const Eigen::Vector3d c = vec3();
  if ((c.array() < 0).any() || (c.array() > 1).any()) fail("has a component outside [0,1]");
  return c.cast<float>();
}

Eigen::Isometry3d JsonReader::pose() const {
  allowOnly({"xyz", "rpy"});
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  read("xyz", xyz);
  read("rpy", rpy);
  // URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = xyz;
  return X;
}

void JsonReader::read(const std::string& key, double& value) const {
  if (has(key)) value = at(key).number();
}
void JsonReader::read(const std::string& key, int& value) const {
  if (has(key)) value = at(key).integer();
}
void JsonReader::read(const std::string& key, bool& value) const {
  if (has(key)) value = at(key).boolean();
}
void JsonReader::read(const std::string& key, std::string& value) const {
  if (has(key)) value = at(key).string();
}
void JsonReader::read(const std::string& key, Eigen::Vector3d& value) const {
  if (has(key)) value = at(key).vec3();
}
void JsonReader::read(const std::string& key, Eigen::Vector3f& color) const {
  if (has(key)) color = at(key).color();
}

void writeFileAtomically(const std::filesystem::path& path, const std::string& contents) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  // Appended piecewise: GCC 12's -Wrestrict misfires on `"." + std::string` at -O3.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp-XXXXXX";
  std::string tmpl = (dir / name).string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw core::InputError(
        path, "cannot create a temporary file in " + dir.string() + ": " + std::strerror(errno));
  size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string err = std::strerror(errno);
      ::close(fd);
      ::unlink(tmpl.c_str());
      throw core::InputError(path, "write failed: " + err);
    }
    written += static_cast<size_t>(n);
  }
  // fsync so a crash after the rename cannot leave an empty file under the final name.
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmpl.c_str());
    throw core::InputError(path, "write failed: " + err);
  }
  ::chmod(tmpl.c_str(), 0644);
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    ::unlink(tmpl.c_str());
    throw core::InputError(path, "cannot rename the temporary file into place: " + err);
  }
}

}  // namespace augment
