#include "sandfish/io/h5.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <numeric>
#include <sstream>

#include "sandfish/errors.hpp"

namespace sandfish::io {

namespace {

std::string file_of(hid_t obj) {
  ssize_t n = H5Fget_name(obj, nullptr, 0);
  if (n <= 0) return "(hdf5)";
  std::string s(static_cast<size_t>(n), '\0');
  H5Fget_name(obj, s.data(), s.size() + 1);
  return s;
}

}  // namespace

std::string system_reason() {
  const int e = errno;
  if (e == ENOSPC || e == EFBIG || e == EIO || e == EDQUOT || e == EROFS || e == EACCES ||
      e == EPERM)
    return std::string(" (") + std::strerror(e) + ")";
  return "";
}

namespace {

[[noreturn]] void fail(hid_t obj, const std::string& what) {
  throw IoError(file_of(obj) + ": HDF5: " + what + system_reason());
}

hid_t check(hid_t id, hid_t obj, const std::string& what) {
  if (id < 0) fail(obj, what);
  return id;
}

// Chunk shape: whole samples along the first dimension, about 256 KiB.
std::vector<hsize_t> chunk_for(const std::vector<hsize_t>& dims, size_t elem) {
  std::vector<hsize_t> c = dims;
  hsize_t per = elem;
  for (size_t i = 1; i < dims.size(); ++i) per *= std::max<hsize_t>(1, dims[i]);
  c[0] = std::max<hsize_t>(1, std::min<hsize_t>(std::max<hsize_t>(dims[0], 1), (1 << 18) / per));
  for (auto& x : c) x = std::max<hsize_t>(1, x);
  return c;
}

Handle compressed_plist(const std::vector<hsize_t>& chunk) {
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  H5Pset_shuffle(dcpl);
  H5Pset_deflate(dcpl, 4);
  return dcpl;
}

struct Silence {
  H5E_auto2_t func;
  void* data;
  Silence() {
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Silence() { H5Eset_auto2(H5E_DEFAULT, func, data); }
};

}  // namespace

void flush_and_close(Handle& file, const std::string& path) {
  if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0)
    throw IoError(path + ": HDF5: cannot write the file out" + system_reason());
  if (file.close() < 0) throw IoError(path + ": HDF5: cannot close the file" + system_reason());
}

Handle create_file(const std::string& path) {
  Silence quiet;
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0)
    throw IoError(path + ": cannot create HDF5 file (does the folder exist and is it writable?)");
  return Handle(f, H5Fclose);
}

Handle open_file(const std::string& path, bool write) {
  Silence quiet;
  hid_t f = H5Fopen(path.c_str(), write ? H5F_ACC_RDWR : H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw IoError(path + ": cannot open as an HDF5 file");
  return Handle(f, H5Fclose);
}

bool exists(hid_t loc, const std::string& path) {
  Silence quiet;
  std::stringstream ss(path);
  std::string part, sofar;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    sofar += "/" + part;
    if (H5Lexists(loc, sofar.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

std::vector<std::string> link_names(hid_t loc) {
  std::vector<std::string> names;
  H5Lvisit(
      loc, H5_INDEX_NAME, H5_ITER_INC,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

Handle require_group(hid_t file, const std::string& path) {
  std::stringstream ss(path);
  std::string part, sofar;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    sofar += "/" + part;
    if (!exists(file, sofar)) {
      hid_t g = check(H5Gcreate2(file, sofar.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), file,
                      "cannot create group " + sofar);
      H5Gclose(g);
    }
  }
  return Handle(check(H5Gopen2(file, path.c_str(), H5P_DEFAULT), file, "cannot open " + path),
                H5Gclose);
}

Handle open_group(hid_t file, const std::string& path) {
  Silence quiet;
  hid_t g = H5Gopen2(file, path.c_str(), H5P_DEFAULT);
  if (g < 0) fail(file, "missing group " + path);
  return Handle(g, H5Gclose);
}

namespace {
// Variable-length UTF-8 strings (H5MD 1.1 asks for them, units included).
void write_vstrings(hid_t obj, const std::string& name, const std::vector<std::string>& values,
                    bool scalar) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hsize_t n = values.size();
  Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), obj,
                 "attribute " + name),
           H5Aclose);
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  if (H5Awrite(a, type, p.data()) < 0) fail(obj, "cannot write attribute " + name);
}
}  // namespace

void attr_string(hid_t obj, const std::string& name, const std::string& value) {
  write_vstrings(obj, name, {value}, true);
}

void attr_strings(hid_t obj, const std::string& name, const std::vector<std::string>& values) {
  write_vstrings(obj, name, values, false);
}

namespace {
template <typename T>
void attr_num(hid_t obj, const std::string& name, hid_t type, const T* v, hsize_t n, bool scalar) {
  Handle space(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose);
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle a(check(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), obj,
                 "attribute " + name),
           H5Aclose);
  if (H5Awrite(a, type, v) < 0) fail(obj, "cannot write attribute " + name);
}
}  // namespace

void attr_double(hid_t obj, const std::string& name, double value) {
  attr_num(obj, name, H5T_NATIVE_DOUBLE, &value, 1, true);
}
void attr_int(hid_t obj, const std::string& name, std::int64_t value) {
  attr_num(obj, name, H5T_NATIVE_INT64, &value, 1, true);
}
void attr_ints(hid_t obj, const std::string& name, const std::vector<int>& values) {
  attr_num(obj, name, H5T_NATIVE_INT, values.data(), values.size(), false);
}

std::string read_attr_string(hid_t obj, const std::string& name) {
  Silence quiet;
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail(obj, "missing attribute " + name);
  Handle ftype(H5Aget_type(a), H5Tclose);
  if (H5Tget_class(ftype) != H5T_STRING) fail(obj, "attribute " + name + " is not a string");
  if (H5Tis_variable_str(ftype) > 0) {  // as h5py writes them
    Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mtype, H5T_VARIABLE);
    H5Tset_cset(mtype, H5Tget_cset(ftype));
    char* p = nullptr;
    H5Aread(a, mtype, &p);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const size_t n = H5Tget_size(ftype);
  Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mtype, n + 1);  // room for the terminator of a NULLTERM memory string
  std::string s(n + 1, '\0');
  H5Aread(a, mtype, s.data());
  s.resize(s.find('\0'));
  return s;
}

namespace {
// A numeric attribute holding one value, read as `mem`.
template <typename T>
T read_scalar_attr(hid_t obj, const std::string& name, hid_t mem) {
  Silence quiet;
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) fail(obj, "missing attribute " + name);
  Handle ftype(H5Aget_type(a), H5Tclose);
  const H5T_class_t c = H5Tget_class(ftype);
  if (c != H5T_FLOAT && c != H5T_INTEGER) fail(obj, "attribute " + name + " is not a number");
  Handle space(H5Aget_space(a), H5Sclose);
  if (H5Sget_simple_extent_npoints(space) != 1)
    fail(obj, "attribute " + name + " must hold one value");
  T v{};
  if (H5Aread(a, mem, &v) < 0) fail(obj, "cannot read attribute " + name);
  return v;
}
}  // namespace

double read_attr_double(hid_t obj, const std::string& name) {
  return read_scalar_attr<double>(obj, name, H5T_NATIVE_DOUBLE);
}

std::int64_t read_attr_int(hid_t obj, const std::string& name) {
  return read_scalar_attr<std::int64_t>(obj, name, H5T_NATIVE_INT64);
}

namespace {
void write_array(hid_t loc, const std::string& name, hid_t type, const void* data,
                 std::vector<hsize_t> dims, size_t elem) {
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
  const hsize_t total =
      std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<hsize_t>());
  Handle dcpl = (total * elem > 4096 && dims[0] > 0)
                    ? compressed_plist(chunk_for(dims, elem))
                    : Handle(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  Handle ds(check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), loc,
                  "cannot create dataset " + name),
            H5Dclose);
  if (total > 0 && H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail(loc, "cannot write " + name);
}
}  // namespace

void write_doubles(hid_t loc, const std::string& name, const std::vector<double>& data,
                   const std::vector<hsize_t>& dims, const std::string& unit) {
  write_array(loc, name, H5T_NATIVE_DOUBLE, data.data(), dims, sizeof(double));
  if (!unit.empty()) {
    Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
    attr_string(ds, "unit", unit);
  }
}

void write_ints(hid_t loc, const std::string& name, const std::vector<std::int64_t>& data,
                const std::vector<hsize_t>& dims) {
  write_array(loc, name, H5T_NATIVE_INT64, data.data(), dims, sizeof(std::int64_t));
}

void write_string(hid_t loc, const std::string& name, const std::string& text) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type, std::max<size_t>(1, text.size()));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle ds(check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  loc, "cannot create dataset " + name),
            H5Dclose);
  if (H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, text.empty() ? "\0" : text.c_str()) < 0)
    fail(loc, "cannot write " + name);
}

namespace {
// A numeric dataset's shape, refusing what cannot be read as numbers and
// what would not fit in memory (a small file can declare 200 million rows).
Handle open_numeric(hid_t loc, const std::string& name, std::vector<hsize_t>& d) {
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail(loc, "missing dataset " + name);
  Handle ftype(H5Dget_type(ds), H5Tclose);
  const H5T_class_t c = H5Tget_class(ftype);
  if (c != H5T_FLOAT && c != H5T_INTEGER)
    fail(loc, "dataset " + name + " does not hold numbers (" +
                  (c == H5T_STRING ? "strings" : "another type") + ")");
  Handle space(H5Dget_space(ds), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail(loc, "dataset " + name + " has no simple shape");
  d.assign(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  double total = 1;
  for (const auto x : d) total *= static_cast<double>(x);
  if (total * 8 > static_cast<double>(kMaxReadBytes))
    fail(loc, fmt::format("dataset {} declares {:.3g} values ({:.3g} GB), more than the {} GB a "
                          "read may take; the file is damaged or not a sandfish file",
                          name, total, total * 8e-9, kMaxReadBytes >> 30));
  return ds;
}
}  // namespace

std::vector<hsize_t> dataset_dims(hid_t loc, const std::string& name) {
  Silence quiet;
  std::vector<hsize_t> d;
  open_numeric(loc, name, d);
  return d;
}

std::vector<double> read_doubles(hid_t loc, const std::string& name, std::vector<hsize_t>* dims) {
  Silence quiet;
  std::vector<hsize_t> d;
  Handle ds = open_numeric(loc, name, d);
  hsize_t total = 1;
  for (auto x : d) total *= x;
  std::vector<double> out(total);
  if (total > 0 && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(loc, "cannot read dataset " + name);
  if (dims) *dims = d;
  return out;
}

std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name) {
  Silence quiet;
  std::vector<hsize_t> d;
  Handle ds = open_numeric(loc, name, d);
  hsize_t total = 1;
  for (auto x : d) total *= x;
  std::vector<std::int64_t> out(static_cast<size_t>(total));
  if (total > 0 && H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(loc, "cannot read dataset " + name);
  return out;
}

std::string read_string(hid_t loc, const std::string& name) {
  Silence quiet;
  Handle ds(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) fail(loc, "missing dataset " + name);
  Handle ftype(H5Dget_type(ds), H5Tclose);
  if (H5Tget_class(ftype) != H5T_STRING) fail(loc, "dataset " + name + " is not a string");
  if (H5Tis_variable_str(ftype) > 0) {
    Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mtype, H5T_VARIABLE);
    H5Tset_cset(mtype, H5Tget_cset(ftype));
    char* p = nullptr;
    H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const size_t n = H5Tget_size(ftype);
  Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(mtype, n + 1);
  std::string s(n + 1, '\0');
  H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data());
  s.resize(s.find('\0'));
  return s;
}

Extendable::Extendable(hid_t loc, const std::string& name, hid_t type,
                       const std::vector<hsize_t>& sample)
    : type_(type), sample_(sample) {
  std::vector<hsize_t> dims{0}, maxdims{H5S_UNLIMITED};
  for (auto s : sample) {
    dims.push_back(s);
    maxdims.push_back(s);
  }
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()),
               H5Sclose);
  std::vector<hsize_t> full = dims;
  full[0] = 1 << 20;
  Handle dcpl = compressed_plist(chunk_for(full, H5Tget_size(type)));
  ds_ = Handle(check(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT),
                     loc, "cannot create dataset " + name),
               H5Dclose);
}

Extendable Extendable::reopen(hid_t loc, const std::string& name, hid_t type, hsize_t keep) {
  Extendable e;
  e.type_ = type;
  e.ds_ =
      Handle(check(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), loc, "cannot open dataset " + name),
             H5Dclose);
  Handle space(H5Dget_space(e.ds_), H5Sclose);
  std::vector<hsize_t> dims(H5Sget_simple_extent_ndims(space));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  if (dims.empty() || keep > dims[0]) fail(e.ds_, "cannot cut dataset " + name);
  e.sample_.assign(dims.begin() + 1, dims.end());
  dims[0] = keep;
  if (H5Dset_extent(e.ds_, dims.data()) < 0) fail(e.ds_, "cannot cut dataset " + name);
  e.n_ = keep;
  return e;
}

void Extendable::append(const void* data) {
  std::vector<hsize_t> dims{n_ + 1}, start{n_}, count{1};
  for (auto s : sample_) {
    dims.push_back(s);
    start.push_back(0);
    count.push_back(s);
  }
  if (H5Dset_extent(ds_, dims.data()) < 0) fail(ds_, "cannot extend dataset");
  Handle fspace(H5Dget_space(ds_), H5Sclose);
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose);
  if (H5Dwrite(ds_, type_, mspace, fspace, H5P_DEFAULT, data) < 0) fail(ds_, "cannot append");
  ++n_;
}

}  // namespace sandfish::io
