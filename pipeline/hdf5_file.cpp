#include "pipeline/hdf5_file.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/input_error.h"

namespace pipeline::hdf5 {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const File& f, const std::string& what) {
  throw core::InputError(f.path(), what);
}

hid_t check(const File& f, hid_t id, const std::string& what) {
  if (id < 0) fail(f, what);
  return id;
}

void check(const File& f, herr_t status, const std::string& what) {
  if (status < 0) fail(f, what);
}

void quietLibrary() {
  static const bool once = [] {
    // No library shutdown at exit: after a failed H5Fclose (a full disk) it would close that file
    // again and crash. Every file is closed by its owner; the process frees the rest.
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // our messages name the object instead
    return true;
  }();
  (void)once;
}

Handle linkCreation(const File& f) {
  Handle lcpl(check(f, H5Pcreate(H5P_LINK_CREATE), "link properties"), H5Pclose);
  check(f, H5Pset_create_intermediate_group(lcpl.get(), 1), "link properties");
  check(f, H5Pset_char_encoding(lcpl.get(), H5T_CSET_UTF8), "link properties");
  return lcpl;
}

Handle simpleSpace(const File& f, const std::vector<hsize_t>& dims) {
  return Handle(
      check(f, H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "dataspace"),
      H5Sclose);
}

Handle utf8String(const File& f, size_t size) {
  Handle type(check(f, H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(f, H5Tset_size(type.get(), size), "string type");
  check(f, H5Tset_cset(type.get(), H5T_CSET_UTF8), "string type");
  return type;
}

// Creation properties of a group or dataset: no modification times, so that the same dataset
// gives the same bytes, and attributes kept in the object header (the default moves more than 8
// into a B-tree and heap of their own, several KB per demo).
Handle untimed(const File& f, hid_t property_class) {
  Handle plist(check(f, H5Pcreate(property_class), "creation properties"), H5Pclose);
  check(f, H5Pset_obj_track_times(plist.get(), 0), "creation properties");
  if (property_class != H5P_FILE_CREATE) {
    check(f, H5Pset_attr_phase_change(plist.get(), 64, 0), "creation properties");
  }
  return plist;
}

// Chunked, shuffled, deflated storage for an array of `dims` with elements of `element` bytes.
Handle compressedLayout(const File& f, const std::vector<hsize_t>& dims, size_t element) {
  Handle dcpl = untimed(f, H5P_DATASET_CREATE);
  const bool empty = std::any_of(dims.begin(), dims.end(), [](hsize_t d) { return d == 0; });
  if (dims.empty() || empty) return dcpl;
  constexpr size_t kChunkBytes = 64 * 1024;
  size_t row_bytes = element;
  for (size_t i = 1; i < dims.size(); ++i) row_bytes *= dims[i];
  std::vector<hsize_t> chunk = dims;
  chunk[0] = std::clamp<hsize_t>(kChunkBytes / row_bytes, 1, dims[0]);
  check(f, H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "chunking");
  if (H5Zfilter_avail(H5Z_FILTER_SHUFFLE) > 0) check(f, H5Pset_shuffle(dcpl.get()), "shuffle");
  if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) check(f, H5Pset_deflate(dcpl.get(), 4), "gzip");
  return dcpl;
}

void writeArray(const File& f, const std::string& name, const std::vector<hsize_t>& dims,
                hid_t file_type, hid_t memory_type, size_t element, const void* data) {
  const Handle space = simpleSpace(f, dims);
  const Handle dcpl = compressedLayout(f, dims, element);
  const Handle lcpl = linkCreation(f);
  const Handle d(check(f,
                       H5Dcreate2(f.id(), name.c_str(), file_type, space.get(), lcpl.get(),
                                  dcpl.get(), H5P_DEFAULT),
                       "cannot create " + name),
                 H5Dclose);
  hsize_t n = 1;
  for (hsize_t x : dims) n *= x;
  if (n > 0) {
    check(f, H5Dwrite(d.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          "cannot write " + name);
  }
}

Handle openDataset(const File& f, const std::string& name) {
  if (!exists(f, name)) fail(f, "has no dataset " + name);
  return Handle(check(f, H5Dopen2(f.id(), name.c_str(), H5P_DEFAULT), "cannot open " + name),
                H5Dclose);
}

// Elements of a dataset of the given class, read as memory_type.
template <typename T>
std::vector<T> readArray(const File& f, const std::string& name, H5T_class_t expected,
                         hid_t memory_type, const char* kind) {
  const Handle d = openDataset(f, name);
  const Handle type(check(f, H5Dget_type(d.get()), name), H5Tclose);
  if (H5Tget_class(type.get()) != expected) fail(f, name + " is not an array of " + kind);
  const Handle space(check(f, H5Dget_space(d.get()), name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) fail(f, name + " has no simple shape");
  std::vector<T> values(static_cast<size_t>(n));
  if (n > 0) {
    check(f, H5Dread(d.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "cannot read " + name);
  }
  return values;
}

Handle openObject(const File& f, const std::string& owner) {
  if (!exists(f, owner)) fail(f, "has no object " + owner);
  return Handle(check(f, H5Oopen(f.id(), owner.c_str(), H5P_DEFAULT), "cannot open " + owner),
                H5Oclose);
}

// memory_type: how `data` holds the values (file_type: how the file stores them).
void writeAttribute(const File& f, const std::string& owner, const std::string& key,
                    hid_t file_type, hid_t memory_type, const Handle& space, const void* data) {
  const Handle object = openObject(f, owner);
  const Handle a(
      check(f,
            H5Acreate2(object.get(), key.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
            "cannot create attribute " + key + " of " + owner),
      H5Aclose);
  if (H5Sget_simple_extent_npoints(space.get()) == 0) return;  // an empty list: nothing to write
  check(f, H5Awrite(a.get(), memory_type, data), "cannot write attribute " + key + " of " + owner);
}

Handle scalarSpace(const File& f) {
  return Handle(check(f, H5Screate(H5S_SCALAR), "dataspace"), H5Sclose);
}

struct OpenAttribute {
  Handle attribute, type, space;
  hssize_t count = 0;
};

OpenAttribute openAttribute(const File& f, const std::string& owner, const std::string& key,
                            H5T_class_t expected, const char* kind) {
  const Handle object = openObject(f, owner);
  if (H5Aexists(object.get(), key.c_str()) <= 0) fail(f, owner + " has no attribute " + key);
  OpenAttribute a;
  const std::string what = "attribute " + key + " of " + owner;
  a.attribute = Handle(check(f, H5Aopen(object.get(), key.c_str(), H5P_DEFAULT), what), H5Aclose);
  a.type = Handle(check(f, H5Aget_type(a.attribute.get()), what), H5Tclose);
  if (H5Tget_class(a.type.get()) != expected) fail(f, what + " is not " + kind);
  a.space = Handle(check(f, H5Aget_space(a.attribute.get()), what), H5Sclose);
  a.count = H5Sget_simple_extent_npoints(a.space.get());
  if (a.count < 0) fail(f, what + " has no simple shape");
  return a;
}

template <typename T>
T integerAttribute(const File& f, const std::string& owner, const std::string& key,
                   hid_t memory_type) {
  const OpenAttribute a = openAttribute(f, owner, key, H5T_INTEGER, "an integer");
  if (a.count != 1) fail(f, "attribute " + key + " of " + owner + " is not one integer");
  T v = 0;
  check(f, H5Aread(a.attribute.get(), memory_type, &v), "attribute " + key);
  return v;
}

std::vector<std::string> readStrings(const File& f, const OpenAttribute& a,
                                     const std::string& what) {
  std::vector<std::string> out;
  if (H5Tis_variable_str(a.type.get()) > 0) {
    const Handle memory = utf8String(f, H5T_VARIABLE);
    std::vector<char*> pointers(static_cast<size_t>(a.count), nullptr);
    if (a.count > 0) check(f, H5Aread(a.attribute.get(), memory.get(), pointers.data()), what);
    for (char* p : pointers) {
      out.emplace_back(p ? p : "");
      H5free_memory(p);
    }
    return out;
  }
  const size_t size = H5Tget_size(a.type.get());
  if (size == 0) fail(f, what + " has strings of size 0");
  std::vector<char> bytes(size * static_cast<size_t>(a.count));
  if (a.count > 0) check(f, H5Aread(a.attribute.get(), a.type.get(), bytes.data()), what);
  for (hssize_t i = 0; i < a.count; ++i) {
    const char* p = bytes.data() + i * size;
    out.emplace_back(p, strnlen(p, size));
  }
  return out;
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

void Handle::reset() {
  if (id_ >= 0 && close_) close_(id_);
  id_ = H5I_INVALID_HID;
}

File File::create(const fs::path& path, const fs::path& shown_as) {
  quietLibrary();
  File f;
  f.path_ = shown_as;
  // The 1.10 format: virtual datasets need it, and its object headers are smaller.
  const Handle fapl(check(f, H5Pcreate(H5P_FILE_ACCESS), "file properties"), H5Pclose);
  check(f, H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V110, H5F_LIBVER_V110), "file format");
  constexpr size_t kGrowth = 64 << 10;  // the file on disk is sized in these steps
  check(f, H5Pset_fapl_core(fapl.get(), kGrowth, /*backing_store=*/1), "memory file");
  const Handle fcpl = untimed(f, H5P_FILE_CREATE);  // the root group's times
  errno = 0;
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (id < 0) fail(f, std::string("cannot be created: ") + std::strerror(errno ? errno : EIO));
  f.file_ = Handle(id, H5Fclose);
  // Dataset headers sized to what they hold (the default leaves ~100 unused bytes in each); a
  // header that gains an attribute grows by a continuation block.
  check(f, H5Fset_dset_no_attrs_hint(id, 1), "dataset header hint");
  return f;
}

File File::open(const fs::path& path) {
  quietLibrary();
  File f;
  f.path_ = path;
  if (!fs::exists(path)) fail(f, "does not exist");
  if (H5Fis_hdf5(path.c_str()) <= 0) fail(f, "is not an HDF5 file");
  f.file_ = Handle(check(f, H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot be opened"),
                   H5Fclose);
  return f;
}

void File::close() {
  if (file_.get() < 0) return;
  // Released either way: a failed close is not retried.
  errno = 0;
  if (H5Fclose(file_.release()) < 0) {
    fail(*this, std::string("could not be written: ") + std::strerror(errno ? errno : EIO));
  }
}

void createGroup(const File& f, const std::string& name) {
  const Handle lcpl = linkCreation(f);
  const Handle gcpl = untimed(f, H5P_GROUP_CREATE);
  Handle(check(f, H5Gcreate2(f.id(), name.c_str(), lcpl.get(), gcpl.get(), H5P_DEFAULT),
               "cannot create group " + name),
         H5Gclose);
}

bool exists(const File& f, const std::string& name) {
  // Each path prefix must exist before the next is asked about (H5Lexists's contract).
  size_t pos = 0;
  while (true) {
    pos = name.find('/', pos + 1);
    const std::string prefix = name.substr(0, pos);
    if (!prefix.empty() && prefix != "/" && H5Lexists(f.id(), prefix.c_str(), H5P_DEFAULT) <= 0) {
      return false;
    }
    if (pos == std::string::npos) return true;
  }
}

std::vector<std::string> members(const File& f, const std::string& group) {
  if (!exists(f, group)) fail(f, "has no group " + group);
  const Handle g(check(f, H5Gopen2(f.id(), group.c_str(), H5P_DEFAULT), "cannot open " + group),
                 H5Gclose);
  H5G_info_t info;
  check(f, H5Gget_info(g.get(), &info), group);
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t size =
        H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (size < 0) fail(f, "cannot list " + group);
    std::string name(static_cast<size_t>(size) + 1, '\0');
    H5Lget_name_by_idx(g.get(), ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<size_t>(size));
    names.push_back(std::move(name));
  }
  return names;
}

void writeDoubles(const File& f, const std::string& name, const std::vector<hsize_t>& dims,
                  const double* data) {
  writeArray(f, name, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double), data);
}

void writeInts(const File& f, const std::string& name, const std::vector<hsize_t>& dims,
               const std::int64_t* data) {
  writeArray(f, name, dims, H5T_STD_I64LE, H5T_NATIVE_INT64, sizeof(std::int64_t), data);
}

// The values padded with NULs to the longest (at least 1 byte), and their fixed-length type.
struct FixedStrings {
  Handle type;
  size_t size = 1;
  std::vector<char> bytes;
};

FixedStrings packFixed(const File& f, const std::vector<std::string>& values) {
  FixedStrings p;
  for (const std::string& v : values) p.size = std::max(p.size, v.size());
  p.type = Handle(check(f, H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  check(f, H5Tset_size(p.type.get(), p.size), "string type");
  check(f, H5Tset_strpad(p.type.get(), H5T_STR_NULLPAD), "string type");
  p.bytes.assign(p.size * values.size(), '\0');
  for (size_t i = 0; i < values.size(); ++i) {
    std::memcpy(p.bytes.data() + i * p.size, values[i].data(), values[i].size());
  }
  return p;
}

void writeFixedStrings(const File& f, const std::string& name,
                       const std::vector<std::string>& values) {
  const FixedStrings p = packFixed(f, values);
  writeArray(f, name, {values.size()}, p.type.get(), p.type.get(), p.size, p.bytes.data());
}

void writeRowView(const File& f, const std::string& name, const std::string& source, hsize_t first,
                  hsize_t rows) {
  const Handle src = openDataset(f, source);
  const Handle src_space(check(f, H5Dget_space(src.get()), source), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(src_space.get());
  if (rank < 1) fail(f, source + " has no rows");
  std::vector<hsize_t> src_dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(src_space.get(), src_dims.data(), nullptr);
  if (first + rows > src_dims[0]) fail(f, name + " views rows past the end of " + source);
  std::vector<hsize_t> view_dims = src_dims, start(src_dims.size(), 0);
  view_dims[0] = rows;
  start[0] = first;
  check(f,
        H5Sselect_hyperslab(src_space.get(), H5S_SELECT_SET, start.data(), nullptr,
                            view_dims.data(), nullptr),
        "selection of " + source);
  const Handle view_space = simpleSpace(f, view_dims);
  const Handle dcpl = untimed(f, H5P_DATASET_CREATE);
  check(f, H5Pset_virtual(dcpl.get(), view_space.get(), ".", source.c_str(), src_space.get()),
        "view of " + source);
  const Handle type(check(f, H5Dget_type(src.get()), source), H5Tclose);
  const Handle lcpl = linkCreation(f);
  Handle(check(f,
               H5Dcreate2(f.id(), name.c_str(), type.get(), view_space.get(), lcpl.get(),
                          dcpl.get(), H5P_DEFAULT),
               "cannot create " + name),
         H5Dclose);
}

std::vector<hsize_t> dims(const File& f, const std::string& name) {
  const Handle d = openDataset(f, name);
  const Handle space(check(f, H5Dget_space(d.get()), name), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) fail(f, name + " has no simple shape");
  std::vector<hsize_t> out(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), out.data(), nullptr);
  return out;
}

std::vector<double> readDoubles(const File& f, const std::string& name) {
  return readArray<double>(f, name, H5T_FLOAT, H5T_NATIVE_DOUBLE, "numbers");
}

std::vector<std::int64_t> readInts(const File& f, const std::string& name) {
  return readArray<std::int64_t>(f, name, H5T_INTEGER, H5T_NATIVE_INT64, "integers");
}

std::vector<std::string> readFixedStrings(const File& f, const std::string& name) {
  const Handle d = openDataset(f, name);
  const Handle type(check(f, H5Dget_type(d.get()), name), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0) {
    fail(f, name + " is not an array of fixed-length strings");
  }
  const size_t size = H5Tget_size(type.get());
  const Handle space(check(f, H5Dget_space(d.get()), name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0 || size == 0) fail(f, name + " has no simple shape");
  std::vector<char> bytes(size * static_cast<size_t>(n));
  if (n > 0) {
    check(f, H5Dread(d.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()),
          "cannot read " + name);
  }
  std::vector<std::string> out;
  for (hssize_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + i * size;
    out.emplace_back(p, strnlen(p, size));
  }
  return out;
}

void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  const std::string& value) {
  const Handle type = utf8String(f, H5T_VARIABLE);
  const char* p = value.c_str();
  writeAttribute(f, owner, key, type.get(), type.get(), scalarSpace(f), &p);
}

void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  const std::vector<std::string>& values) {
  const Handle type = utf8String(f, H5T_VARIABLE);
  std::vector<const char*> pointers;
  for (const std::string& v : values) pointers.push_back(v.c_str());
  writeAttribute(f, owner, key, type.get(), type.get(), simpleSpace(f, {values.size()}),
                 pointers.data());
}

void setFixedStringsAttribute(const File& f, const std::string& owner, const std::string& key,
                              const std::vector<std::string>& values) {
  const FixedStrings p = packFixed(f, values);
  writeAttribute(f, owner, key, p.type.get(), p.type.get(), simpleSpace(f, {values.size()}),
                 p.bytes.data());
}

void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  std::int64_t value) {
  writeAttribute(f, owner, key, H5T_STD_I64LE, H5T_NATIVE_INT64, scalarSpace(f), &value);
}

void setAttributeU64(const File& f, const std::string& owner, const std::string& key,
                     std::uint64_t value) {
  writeAttribute(f, owner, key, H5T_STD_U64LE, H5T_NATIVE_UINT64, scalarSpace(f), &value);
}

void setAttribute(const File& f, const std::string& owner, const std::string& key, double value) {
  writeAttribute(f, owner, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, scalarSpace(f), &value);
}

void setAttribute(const File& f, const std::string& owner, const std::string& key,
                  const std::vector<hsize_t>& dims, const double* values) {
  writeAttribute(f, owner, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, simpleSpace(f, dims), values);
}

bool hasAttribute(const File& f, const std::string& owner, const std::string& key) {
  const Handle object = openObject(f, owner);
  return H5Aexists(object.get(), key.c_str()) > 0;
}

std::string stringAttribute(const File& f, const std::string& owner, const std::string& key) {
  const OpenAttribute a = openAttribute(f, owner, key, H5T_STRING, "a string");
  const std::string what = "attribute " + key + " of " + owner;
  if (a.count != 1) fail(f, what + " is not one string");
  return readStrings(f, a, what).front();
}

std::vector<std::string> stringsAttribute(const File& f, const std::string& owner,
                                          const std::string& key) {
  const OpenAttribute a = openAttribute(f, owner, key, H5T_STRING, "strings");
  return readStrings(f, a, "attribute " + key + " of " + owner);
}

std::int64_t intAttribute(const File& f, const std::string& owner, const std::string& key) {
  return integerAttribute<std::int64_t>(f, owner, key, H5T_NATIVE_INT64);
}

std::uint64_t u64Attribute(const File& f, const std::string& owner, const std::string& key) {
  return integerAttribute<std::uint64_t>(f, owner, key, H5T_NATIVE_UINT64);
}

std::vector<double> doublesAttribute(const File& f, const std::string& owner,
                                     const std::string& key) {
  const OpenAttribute a = openAttribute(f, owner, key, H5T_FLOAT, "numbers");
  std::vector<double> v(static_cast<size_t>(a.count));
  if (a.count > 0) {
    check(f, H5Aread(a.attribute.get(), H5T_NATIVE_DOUBLE, v.data()), "attribute " + key);
  }
  return v;
}

}  // namespace pipeline::hdf5
