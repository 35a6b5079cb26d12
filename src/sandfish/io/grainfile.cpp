#include "sandfish/io/grainfile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "sandfish/errors.hpp"
#include "sandfish/io/h5.hpp"
#include "sandfish/io/h5md.hpp"

namespace sandfish::io {

namespace {
std::string shape_text(const std::vector<hsize_t>& d) {
  std::string t;
  for (const auto x : d) t += (t.empty() ? "" : " x ") + std::to_string(x);
  return t.empty() ? "a scalar" : t;
}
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
    // H5MD 1.1 (the grains as a particles group of time-independent elements:
    // the same datasets, hard-linked, so readers of either layout find them).
    write_h5md_header(file, f.author);
    Handle pg = require_group(file, "/particles/grains");
    for (const char* d : {"position", "velocity", "angular_velocity", "radius", "id"}) {
      const std::string src = std::string("/grains/") + d;
      if (H5Lcreate_hard(file, src.c_str(), pg, d, H5P_DEFAULT, H5P_DEFAULT) < 0)
        throw IoError(tmp + ": HDF5: cannot link " + src + system_reason());
    }
    Handle box = require_group(file, "/particles/grains/box");
    attr_int(box, "dimension", 3);
    attr_strings(box, "boundary", {"none", "none", "none"});
    write_doubles(box, "edges", {f.container[0], f.container[1], f.container[2]}, {3}, "m");
    if (!f.state.empty()) {
      Handle st = require_group(file, "/state");
      for (const auto& [name, v] : f.state.all()) write_doubles(st, name, v, {v.size()});
    }
    flush_and_close(file, tmp);  // a full disk fails here: no rename, no whole-looking file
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
  // Shapes first: N x 3 vectors and N radii and ids, the same N.
  const auto rd = dataset_dims(g, "radius");
  if (rd.size() != 1) throw IoError(path + ": /grains/radius must be one value per grain");
  const hsize_t n = rd[0];
  for (const char* name : {"position", "velocity", "angular_velocity"}) {
    const auto d = dataset_dims(g, name);
    if (d.size() != 2 || d[0] != n || d[1] != 3)
      throw IoError(fmt::format("{}: /grains/{} must be {} x 3 (one vector per grain), not {}",
                                path, name, n, shape_text(d)));
  }
  if (const auto d = dataset_dims(g, "id"); d.size() != 1 || d[0] != n)
    throw IoError(
        fmt::format("{}: /grains/id must hold {} values, not {}", path, n, shape_text(d)));
  split(read_doubles(g, "position"), s.x, s.y, s.z);
  split(read_doubles(g, "velocity"), s.vx, s.vy, s.vz);
  split(read_doubles(g, "angular_velocity"), s.wx, s.wy, s.wz);
  s.r = read_doubles(g, "radius");
  auto ids = read_ints(g, "id");
  for (const auto id : ids)
    if (id < 0 || id > 0xffffffffll)
      throw IoError(fmt::format("{}: /grains/id holds {}, outside 0..2^32-1", path, id));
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
  validate(f, path);
  return f;
}

void validate(const GrainFile& f, const std::string& path) {
  const auto& s = f.grains;
  const std::size_t n = s.size();
  if (!std::isfinite(f.time) || f.time < 0)
    throw IoError(fmt::format("{}: the 'time' attribute is {}, not a time >= 0", path, f.time));
  if (n == 0) return;  // a checkpoint of a kind without grains (vacuum)
  if (!(f.density > 0) || !std::isfinite(f.density))
    throw IoError(
        fmt::format("{}: the 'density' attribute is {}, not a density > 0", path, f.density));
  for (int d = 0; d < 3; ++d)
    if (!(f.container[d] > 0) || !std::isfinite(f.container[d]))
      throw IoError(fmt::format("{}: /container is [{}, {}, {}]; every side must be > 0", path,
                                f.container[0], f.container[1], f.container[2]));
  const auto& L = f.container;
  for (std::size_t i = 0; i < n; ++i) {
    const double v[] = {s.x[i],  s.y[i],  s.z[i],  s.vx[i], s.vy[i],
                        s.vz[i], s.wx[i], s.wy[i], s.wz[i]};
    for (const double x : v)
      if (!std::isfinite(x))
        throw IoError(
            fmt::format("{}: grain {} (row {}) has a non-finite position, velocity or "
                        "spin",
                        path, s.id[i], i));
    if (!(s.r[i] > 0) || !std::isfinite(s.r[i]))
      throw IoError(fmt::format("{}: grain {} (row {}) has radius {}; radii must be > 0", path,
                                s.id[i], i, s.r[i]));
    const double r = s.r[i];
    if (s.x[i] < -r || s.x[i] > L[0] + r || s.y[i] < -r || s.y[i] > L[1] + r || s.z[i] < -r)
      throw IoError(
          fmt::format("{}: grain {} (row {}) at [{:.4g}, {:.4g}, {:.4g}] m lies outside "
                      "the file's container [{:.4g}, {:.4g}, {:.4g}] m",
                      path, s.id[i], i, s.x[i], s.y[i], s.z[i], L[0], L[1], L[2]));
  }
  std::vector<std::uint32_t> ids = s.id;
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end())
    throw IoError(path + ": /grains/id holds the same id twice");
  const dem::WorstPair w = dem::worst_overlap(s);
  if (w.overlap > kMaxFileOverlap)
    throw IoError(
        fmt::format("{}: grains {} and {} (rows {} and {}) overlap by {:.1f}% of their "
                    "summed radii (a bed at rest overlaps by well under 1%; at most "
                    "{:.0f}% is accepted): a damaged or hand-made file",
                    path, s.id[w.a], s.id[w.b], w.a, w.b, 100 * w.overlap, 100 * kMaxFileOverlap));
}

}  // namespace sandfish::io
