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
  void reset() { close(); }
  // Closes now and returns the close's status (< 0: failed; for a file,
  // its last data did not reach the disk).
  herr_t close() {
    herr_t r = 0;
    if (id_ >= 0 && close_) r = close_(id_);
    id_ = -1;
    return r;
  }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

// The most one dataset read may allocate (a small file can declare more rows
// than the machine holds): 8 GiB, about 100 million grains' positions.
inline constexpr std::uint64_t kMaxReadBytes = 8ull << 30;

// " (reason)" where the last system call failed for a reason a user can act
// on (a full disk, a file-size limit, a read-only mount; HDF5's POSIX driver
// leaves errno set), else "".
std::string system_reason();

Handle create_file(const std::string& path);  // truncates
// Writes a file out and closes it; throws IoError (path and the system's
// reason) if either fails, so a file cut short by a full disk is never
// taken for whole.
void flush_and_close(Handle& file, const std::string& path);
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
// The shape of a numeric dataset, without reading it.
std::vector<hsize_t> dataset_dims(hid_t loc, const std::string& name);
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
