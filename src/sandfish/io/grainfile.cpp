#include "sandfish/io/grainfile.hpp"

#include <filesystem>

#include "sandfish/errors.hpp"
#include "sandfish/io/h5.hpp"

namespace sandfish::io {

namespace {
std::vector<double> interleave(const std::vector<double>& a, const std::vector<double>& b,
                               const std::vector<double>& c) {
  std::vector<double> out(3 * a.size());
  for (size_t i = 0; i < a.size(); ++i) {
    out[3 * i] = a[i];
    out[3 * i + 1] = b[i];
    out[3 * i + 2] = c[i];
  }
  return out;
}
void split(const std::vector<double>& in, std::vector<double>& a, std::vector<double>& b,
           std::vector<double>& c) {
  const size_t n = in.size() / 3;
  a.resize(n);
  b.resize(n);
  c.resize(n);
  for (size_t i = 0; i < n; ++i) {
    a[i] = in[3 * i];
    b[i] = in[3 * i + 1];
    c[i] = in[3 * i + 2];
  }
}
}  // namespace

void write_grain_file(const std::string& path, const GrainFile& f) {
  const std::string tmp = path + ".partial";
  {
    Handle file = create_file(tmp);
    attr_string(file, "format", f.format);
    attr_double(file, "time", f.time);
    attr_int(file, "step", static_cast<std::int64_t>(f.step));
    attr_string(file, "phase", f.phase);
    attr_double(file, "density", f.density);
    write_doubles(file, "container", {f.container[0], f.container[1], f.container[2]}, {3}, "m");
    write_string(file, "scene", f.scene_yaml);
    Handle g = require_group(file, "/grains");
    const auto& s = f.grains;
    const hsize_t n = s.size();
    write_doubles(g, "position", interleave(s.x, s.y, s.z), {n, 3}, "m");
    write_doubles(g, "velocity", interleave(s.vx, s.vy, s.vz), {n, 3}, "m s-1");
    write_doubles(g, "angular_velocity", interleave(s.wx, s.wy, s.wz), {n, 3}, "rad s-1");
    write_doubles(g, "radius", s.r, {n}, "m");
    write_ints(g, "id", std::vector<std::int64_t>(s.id.begin(), s.id.end()), {n});
    if (!f.state.empty()) {
      Handle st = require_group(file, "/state");
      for (const auto& [name, v] : f.state.all()) write_doubles(st, name, v, {v.size()});
    }
    H5Fflush(file, H5F_SCOPE_GLOBAL);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw IoError(tmp + ": cannot rename to " + path + ": " + ec.message());
}

GrainFile read_grain_file(const std::string& path) {
  GrainFile f;
  Handle file = open_file(path);
  f.format = read_attr_string(file, "format");
  if (f.format.rfind("sandfish-", 0) != 0)
    throw IoError(path + ": not a sandfish bed or checkpoint file (format '" + f.format + "')");
  f.time = read_attr_double(file, "time");
  f.step = static_cast<std::uint64_t>(read_attr_int(file, "step"));
  f.phase = read_attr_string(file, "phase");
  f.density = read_attr_double(file, "density");
  auto c = read_doubles(file, "container");
  if (c.size() != 3) throw IoError(path + ": /container must hold 3 numbers");
  f.container = {c[0], c[1], c[2]};
  f.scene_yaml = read_string(file, "scene");
  Handle g = open_group(file, "/grains");
  auto& s = f.grains;
  split(read_doubles(g, "position"), s.x, s.y, s.z);
  split(read_doubles(g, "velocity"), s.vx, s.vy, s.vz);
  split(read_doubles(g, "angular_velocity"), s.wx, s.wy, s.wz);
  s.r = read_doubles(g, "radius");
  auto ids = read_ints(g, "id");
  s.id.assign(ids.begin(), ids.end());
  if (exists(file, "/state")) {
    Handle st = open_group(file, "/state");
    std::vector<std::string> names;
    H5Literate(
        st, H5_INDEX_NAME, H5_ITER_INC, nullptr,
        [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
          static_cast<std::vector<std::string>*>(out)->push_back(name);
          return 0;
        },
        &names);
    for (const auto& name : names) f.state.put(name, read_doubles(st, name));
  }
  const size_t n = s.x.size();
  if (s.vx.size() != n || s.wx.size() != n || s.r.size() != n || s.id.size() != n)
    throw IoError(path + ": grain arrays have different lengths");
  return f;
}

}  // namespace sandfish::io
