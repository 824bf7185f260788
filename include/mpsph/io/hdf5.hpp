#pragma once
// Thin RAII layer over the HDF5 C API: handles that close themselves, and the
// few attribute/dataset operations the snapshot code needs. Every failure
// throws mpsph::Error naming the file and object.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace mpsph::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return id_; }
  explicit operator bool() const { return id_ >= 0; }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::string& path);
Handle open_file(const std::string& path);  // read-only
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& name);

// Scalar attributes (scalar dataspace; strings fixed-length, null-terminated).
void attr(hid_t obj, const std::string& name, double v);
void attr(hid_t obj, const std::string& name, std::int32_t v);
void attr(hid_t obj, const std::string& name, const std::string& v);
// 1-D array attributes.
void attr(hid_t obj, const std::string& name, const std::vector<double>& v);
void attr(hid_t obj, const std::string& name, const std::vector<std::uint32_t>& v);
void attr(hid_t obj, const std::string& name, const std::vector<std::uint64_t>& v);

bool has_attr(hid_t obj, const std::string& name);
double attr_double(hid_t obj, const std::string& name);
std::int64_t attr_int(hid_t obj, const std::string& name);
std::string attr_string(hid_t obj, const std::string& name);
std::vector<double> attr_doubles(hid_t obj, const std::string& name);
std::vector<std::uint64_t> attr_uints(hid_t obj, const std::string& name);
// Signed, so that a count stored as -5 reads as -5, not as 0 (HDF5 clips
// negative values converted to unsigned); 2^64-1 reads as 2^63-1.
std::vector<std::int64_t> attr_ints(hid_t obj, const std::string& name);
std::vector<std::string> attr_names(hid_t obj);

// Chunked 1-D (cols = 0) or 2-D (n, cols) dataset of `mem_type` values stored
// as `file_type`.
Handle write_dataset(hid_t parent, const std::string& name, hid_t mem_type, hid_t file_type,
                     std::size_t n, std::size_t cols, const void* data);
struct DatasetShape {
  std::size_t n = 0, cols = 0;  // cols = 0 for 1-D
};
DatasetShape dataset_shape(hid_t parent, const std::string& name);
// Bytes the dataset occupies in the file (0 if never written).
std::size_t dataset_storage_bytes(hid_t parent, const std::string& name);
// Reads the whole dataset converted to mem_type (HDF5 converts float<->double).
void read_dataset(hid_t parent, const std::string& name, hid_t mem_type, void* out);
// Rows [first, first + n) of a 1-D or 2-D dataset (every column), converted.
void read_dataset_rows(hid_t parent, const std::string& name, hid_t mem_type, std::size_t first, std::size_t n,
                       void* out);

std::string library_version();

}  // namespace mpsph::h5
