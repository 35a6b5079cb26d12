#pragma once
// Thin RAII helpers over the HDF5 C API, shared by the H5MD writer, the bed
// file and checkpoints. Every failure throws IoError naming the file.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace sandfish::io {

// Owns one hid_t and closes it with the right H5*close.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), close_(closer) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept { *this = std::move(o); }
  Handle& operator=(Handle&& o) noexcept {
    reset();
    id_ = o.id_;
    close_ = o.close_;
    o.id_ = -1;
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::string& path);  // truncates
Handle open_file(const std::string& path, bool write = false);
// Group at a slash path, creating parents as needed.
Handle require_group(hid_t file, const std::string& path);
Handle open_group(hid_t file, const std::string& path);
bool exists(hid_t loc, const std::string& path);
// Every link below `loc`, recursively, as paths relative to it.
std::vector<std::string> link_names(hid_t loc);

// Attributes.
void attr_string(hid_t obj, const std::string& name, const std::string& value);
void attr_strings(hid_t obj, const std::string& name, const std::vector<std::string>& values);
void attr_double(hid_t obj, const std::string& name, double value);
void attr_int(hid_t obj, const std::string& name, std::int64_t value);
void attr_ints(hid_t obj, const std::string& name, const std::vector<int>& values);
std::string read_attr_string(hid_t obj, const std::string& name);
double read_attr_double(hid_t obj, const std::string& name);
std::int64_t read_attr_int(hid_t obj, const std::string& name);

// Fixed-size datasets (compressed when larger than a chunk).
void write_doubles(hid_t loc, const std::string& name, const std::vector<double>& data,
                   const std::vector<hsize_t>& dims, const std::string& unit = "");
void write_ints(hid_t loc, const std::string& name, const std::vector<std::int64_t>& data,
                const std::vector<hsize_t>& dims);
void write_string(hid_t loc, const std::string& name, const std::string& text);
std::vector<double> read_doubles(hid_t loc, const std::string& name,
                                 std::vector<hsize_t>* dims = nullptr);
std::vector<std::int64_t> read_ints(hid_t loc, const std::string& name);
std::string read_string(hid_t loc, const std::string& name);

// A dataset whose first dimension grows by one sample at a time.
class Extendable {
 public:
  Extendable() = default;
  Extendable(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& sample);
  // An existing one, cut to its first `keep` samples (appends continue there).
  static Extendable reopen(hid_t loc, const std::string& name, hid_t type, hsize_t keep);
  // Append one sample (product of `sample` elements of the dataset type).
  void append(const void* data);
  hid_t id() const { return ds_.get(); }
  hsize_t size() const { return n_; }

 private:
  Handle ds_;
  hid_t type_ = -1;
  std::vector<hsize_t> sample_;
  hsize_t n_ = 0;
};

}  // namespace sandfish::io
