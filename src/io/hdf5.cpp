#include "mpsph/io/hdf5.hpp"

#include "mpsph/core/error.hpp"

namespace mpsph::h5 {

namespace {

hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw Error("HDF5: " + what);
  return id;
}

std::string obj_name(hid_t obj) {
  char buf[512];
  ssize_t n = H5Iget_name(obj, buf, sizeof buf);
  std::string name = n > 0 ? std::string(buf) : std::string("?");
  char fbuf[1024];
  ssize_t fn = H5Fget_name(obj, fbuf, sizeof fbuf);
  if (fn > 0) name = std::string(fbuf) + ":" + name;
  return name;
}

// Silences HDF5's own error stack printing: we report errors ourselves.
struct QuietHdf5 {
  QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};
const QuietHdf5 quiet_once;

void write_attr(hid_t obj, const std::string& name, hid_t type, hid_t space, const void* v) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT),
                 "cannot create attribute " + name + " on " + obj_name(obj)),
           H5Aclose);
  if (H5Awrite(a.id(), type, v) < 0) throw Error("HDF5: cannot write attribute " + name);
}

Handle scalar_space() { return Handle(H5Screate(H5S_SCALAR), H5Sclose); }
Handle vector_space(std::size_t n) {
  hsize_t d = n;
  return Handle(H5Screate_simple(1, &d, nullptr), H5Sclose);
}

Handle open_attr(hid_t obj, const std::string& name) {
  if (H5Aexists(obj, name.c_str()) <= 0) throw Error("HDF5: " + obj_name(obj) + " has no attribute " + name);
  return Handle(check(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "cannot open attribute " + name), H5Aclose);
}

}  // namespace

Handle create_file(const std::string& path) {
  return Handle(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "cannot create " + path),
                H5Fclose);
}

Handle open_file(const std::string& path) {
  if (H5Fis_hdf5(path.c_str()) <= 0) throw Error(path + ": not an HDF5 file (or cannot be read)");
  return Handle(check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open " + path), H5Fclose);
}

Handle create_group(hid_t parent, const std::string& name) {
  return Handle(check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "cannot create group " + name),
                H5Gclose);
}

Handle open_group(hid_t parent, const std::string& name) {
  if (!exists(parent, name)) throw Error(obj_name(parent) + ": group " + name + " is missing");
  return Handle(check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open group " + name), H5Gclose);
}

bool exists(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

void attr(hid_t obj, const std::string& name, double v) { write_attr(obj, name, H5T_NATIVE_DOUBLE, scalar_space().id(), &v); }
void attr(hid_t obj, const std::string& name, std::int32_t v) { write_attr(obj, name, H5T_NATIVE_INT32, scalar_space().id(), &v); }
void attr(hid_t obj, const std::string& name, const std::string& v) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.id(), v.size() + 1);
  H5Tset_strpad(t.id(), H5T_STR_NULLTERM);
  write_attr(obj, name, t.id(), scalar_space().id(), v.c_str());
}
void attr(hid_t obj, const std::string& name, const std::vector<double>& v) {
  write_attr(obj, name, H5T_NATIVE_DOUBLE, vector_space(v.size()).id(), v.data());
}
void attr(hid_t obj, const std::string& name, const std::vector<std::uint32_t>& v) {
  write_attr(obj, name, H5T_NATIVE_UINT32, vector_space(v.size()).id(), v.data());
}
void attr(hid_t obj, const std::string& name, const std::vector<std::uint64_t>& v) {
  write_attr(obj, name, H5T_NATIVE_UINT64, vector_space(v.size()).id(), v.data());
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

double attr_double(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) throw Error("HDF5: cannot read attribute " + name);
  return v;
}

std::int64_t attr_int(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  std::int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) throw Error("HDF5: cannot read attribute " + name);
  return v;
}

std::string attr_string(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  Handle t(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(t.id()) != H5T_STRING) throw Error("HDF5: attribute " + name + " is not a string");
  if (H5Tis_variable_str(t.id()) > 0) throw Error("HDF5: attribute " + name + " is a variable-length string");
  std::string s(H5Tget_size(t.id()), '\0');
  if (H5Aread(a.id(), t.id(), s.data()) < 0) throw Error("HDF5: cannot read attribute " + name);
  if (auto z = s.find('\0'); z != std::string::npos) s.resize(z);
  return s;
}

std::vector<double> attr_doubles(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  Handle s(H5Aget_space(a.id()), H5Sclose);
  std::vector<double> v(std::max<hssize_t>(1, H5Sget_simple_extent_npoints(s.id())));
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, v.data()) < 0) throw Error("HDF5: cannot read attribute " + name);
  return v;
}

std::vector<std::uint64_t> attr_uints(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  Handle s(H5Aget_space(a.id()), H5Sclose);
  std::vector<std::uint64_t> v(std::max<hssize_t>(1, H5Sget_simple_extent_npoints(s.id())));
  if (H5Aread(a.id(), H5T_NATIVE_UINT64, v.data()) < 0) throw Error("HDF5: cannot read attribute " + name);
  return v;
}

std::vector<std::int64_t> attr_ints(hid_t obj, const std::string& name) {
  Handle a = open_attr(obj, name);
  Handle s(H5Aget_space(a.id()), H5Sclose);
  std::vector<std::int64_t> v(std::max<hssize_t>(1, H5Sget_simple_extent_npoints(s.id())));
  if (H5Aread(a.id(), H5T_NATIVE_INT64, v.data()) < 0) throw Error("HDF5: cannot read attribute " + name);
  return v;
}

std::vector<std::string> attr_names(hid_t obj) {
  std::vector<std::string> out;
  H5O_info_t info;
#if H5_VERSION_GE(1, 12, 0)
  H5Oget_info3(obj, &info, H5O_INFO_NUM_ATTRS);
#else
  H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS);
#endif
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    char buf[256];
    H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, buf, sizeof buf, H5P_DEFAULT);
    out.emplace_back(buf);
  }
  return out;
}

Handle write_dataset(hid_t parent, const std::string& name, hid_t mem_type, hid_t file_type, std::size_t n,
                     std::size_t cols, const void* data) {
  hsize_t dims[2] = {n, cols};
  const int rank = cols ? 2 : 1;
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose);
  Handle plist(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  // No modification times in the file: the same data gives the same bytes.
  H5Pset_obj_track_times(plist.id(), 0);
  if (n > 0) {
    hsize_t chunk[2] = {std::min<hsize_t>(n, 65536), cols};
    H5Pset_chunk(plist.id(), rank, chunk);
  }
  Handle ds(check(H5Dcreate2(parent, name.c_str(), file_type, space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT),
                  "cannot create dataset " + name),
            H5Dclose);
  if (n > 0 && H5Dwrite(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    throw Error("HDF5: cannot write dataset " + name);
  return ds;
}

DatasetShape dataset_shape(hid_t parent, const std::string& name) {
  if (!exists(parent, name)) throw Error(obj_name(parent) + ": dataset " + name + " is missing");
  Handle ds(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name), H5Dclose);
  Handle s(H5Dget_space(ds.id()), H5Sclose);
  hsize_t dims[3] = {0, 0, 0};
  const int rank = H5Sget_simple_extent_ndims(s.id());
  if (rank < 1 || rank > 2) throw Error(obj_name(ds.id()) + ": dataset has rank " + std::to_string(rank));
  H5Sget_simple_extent_dims(s.id(), dims, nullptr);
  return {std::size_t(dims[0]), rank == 2 ? std::size_t(dims[1]) : 0};
}

std::size_t dataset_storage_bytes(hid_t parent, const std::string& name) {
  Handle ds(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name), H5Dclose);
  return std::size_t(H5Dget_storage_size(ds.id()));
}

void read_dataset(hid_t parent, const std::string& name, hid_t mem_type, void* out) {
  Handle ds(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name), H5Dclose);
  if (H5Dread(ds.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
    throw Error("HDF5: cannot read dataset " + obj_name(ds.id()));
}

void read_dataset_rows(hid_t parent, const std::string& name, hid_t mem_type, std::size_t first, std::size_t n,
                       void* out) {
  Handle ds(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "cannot open dataset " + name), H5Dclose);
  Handle file_space(H5Dget_space(ds.id()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(file_space.id());
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(file_space.id(), dims, nullptr);
  if (rank < 1 || rank > 2 || first + n > dims[0])
    throw Error("HDF5: rows " + std::to_string(first) + " to " + std::to_string(first + n) + " of dataset " +
                obj_name(ds.id()) + " do not exist");
  const hsize_t start[2] = {hsize_t(first), 0}, count[2] = {hsize_t(n), rank == 2 ? dims[1] : 1};
  H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start, nullptr, count, nullptr);
  Handle mem_space(H5Screate_simple(rank, count, nullptr), H5Sclose);
  if (H5Dread(ds.id(), mem_type, mem_space.id(), file_space.id(), H5P_DEFAULT, out) < 0)
    throw Error("HDF5: cannot read dataset " + obj_name(ds.id()));
}

std::string library_version() {
  unsigned maj, min, rel;
  H5get_libversion(&maj, &min, &rel);
  return std::to_string(maj) + "." + std::to_string(min) + "." + std::to_string(rel);
}

}  // namespace mpsph::h5
