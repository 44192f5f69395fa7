// Thin RAII over Debian's HDF5 C library for the dataset export: owned identifiers, datasets of
// doubles and integers (chunked, shuffled and deflated when the build has the filter), virtual
// datasets that view rows of another dataset of the same file, and UTF-8 string attributes. Every
// failure throws core::InputError naming the file and the object; the library's own error
// printing is switched off (the message says what failed).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pipeline::hdf5 {

// An owned hid_t, closed by the matching H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  void reset();
  // Gives up ownership without closing.
  hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

class File {
 public:
  // A new file (truncating `path`) built in memory (HDF5's core driver) and written to `path`
  // in one piece by close(): a full disk then fails close() cleanly, where a failed write in the
  // middle of the library's own flushing would leave it half-closed. Messages name `shown_as`
  // (e.g. the final name of a file written under a temporary one).
  static File create(const std::filesystem::path& path, const std::filesystem::path& shown_as);
  static File open(const std::filesystem::path& path);         // read only
  const std::filesystem::path& path() const { return path_; }  // as messages name it
  hid_t id() const { return file_.get(); }
  // Writes the file and closes it; throws when the write fails (e.g. a full disk).
  void close();

 private:
  std::filesystem::path path_;
  Handle file_;
};

// Names are full paths inside the file ("/data/demo_0/obs"). Create a dataset's groups first:
// groups made on the way carry modification times (the file's bytes would then vary).
void createGroup(const File& f, const std::string& name);
bool exists(const File& f, const std::string& name);
// The names of a group's members, in creation order if tracked, else by name.
std::vector<std::string> members(const File& f, const std::string& group);

// Row-major arrays with dims (the first is the row count). Chunks hold whole rows, about
// chunk_bytes each; gzip level 4 with the shuffle filter when the library has them.
void writeDoubles(const File& f, const std::string& name, const std::vector<hsize_t>& dims,
                  const double* data);
void writeInts(const File& f, const std::string& name, const std::vector<hsize_t>& dims,
               const std::int64_t* data);
// Fixed-length byte strings (numpy dtype S): robomimic's mask/ entries.
void writeFixedStrings(const File& f, const std::string& name,
                       const std::vector<std::string>& values);
// A dataset with `rows` rows viewing rows [first, first + rows) of `source` (same file, same
// trailing dims). h5py and robomimic read it as a plain array.
void writeRowView(const File& f, const std::string& name, const std::string& source, hsize_t first,
                  hsize_t rows);

std::vector<hsize_t> dims(const File& f, const std::string& name);
std::vector<double> readDoubles(const File& f, const std::string& name);
std::vector<std::int64_t> readInts(const File& f, const std::string& name);
std::vector<std::string> readFixedStrings(const File& f, const std::string& name);

// Attributes on the object `owner` (a group or dataset path).
void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  const std::string& value);
void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  const std::vector<std::string>& values);
// Fixed-length byte strings (numpy dtype S; h5py reads bytes): stored in the object header, where
// variable-length ones each cost a global-heap object.
void setFixedStringsAttribute(const File& f, const std::string& owner, const std::string& key,
                              const std::vector<std::string>& values);
void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  std::int64_t value);
void setAttributeU64(const File& f, const std::string& owner, const std::string& key,
                     std::uint64_t value);
void setAttribute(const File& f, const std::string& owner, const std::string& key, double value);
void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  const std::vector<hsize_t>& dims, const double* values);

bool hasAttribute(const File& f, const std::string& owner, const std::string& key);
std::string stringAttribute(const File& f, const std::string& owner, const std::string& key);
std::vector<std::string> stringsAttribute(const File& f, const std::string& owner,
                                          const std::string& key);
std::int64_t intAttribute(const File& f, const std::string& owner, const std::string& key);
std::uint64_t u64Attribute(const File& f, const std::string& owner, const std::string& key);
std::vector<double> doublesAttribute(const File& f, const std::string& owner,
                                     const std::string& key);

}  // namespace pipeline::hdf5
