#include "sandfish/io/vtk.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <filesystem>

#include "sandfish/errors.hpp"
#include "sandfish/io/atomic.hpp"
#include "sandfish/io/h5.hpp"

namespace sandfish::io {
namespace fs = std::filesystem;

namespace {

// One VTK XML file with its arrays in a raw appended block: each array is a
// UInt64 byte count and its bytes, referenced by offset.
class VtkFile {
 public:
  template <typename T>
  std::string array(const std::string& name, const char* type, int components,
                    const std::vector<T>& data) {
    const std::uint64_t bytes = data.size() * sizeof(T);
    const std::string tag = fmt::format(
        "<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"appended\" "
        "offset=\"{}\"/>\n",
        type, name, components, blob_.size());
    blob_.append(reinterpret_cast<const char*>(&bytes), sizeof bytes);
    blob_.append(reinterpret_cast<const char*>(data.data()), bytes);
    return tag;
  }
  std::string finish(const std::string& kind, const std::string& body) const {
    return fmt::format(
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"{}\" version=\"1.0\" "
               "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<{}>\n{}</{}>\n"
               "<AppendedData encoding=\"raw\">\n_",
               kind, kind, body, kind) +
           blob_ + "\n</AppendedData>\n</VTKFile>\n";
  }

 private:
  std::string blob_;
};

// Row k of a [T, ...] time series.
std::vector<double> read_row(hid_t file, const std::string& name, hsize_t k,
                             std::vector<hsize_t>& dims) {
  Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!ds.valid()) throw IoError("missing dataset " + name);
  Handle space(H5Dget_space(ds), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space);
  dims.assign(rank, 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  std::vector<hsize_t> start(rank, 0), count = dims;
  start[0] = k;
  count[0] = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  hsize_t n = 1;
  for (int d = 1; d < rank; ++d) n *= dims[d];
  Handle mem(H5Screate_simple(1, &n, nullptr), H5Sclose);
  std::vector<double> out(n);
  if (H5Dread(ds, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, out.data()) < 0)
    throw IoError("cannot read " + name);
  return out;
}

std::string grains_vtu(hid_t f, hsize_t k, const std::vector<double>& radius,
                       const std::vector<std::int64_t>& id,
                       const std::vector<std::string>& fields) {
  std::vector<hsize_t> dims;
  const auto pos = read_row(f, "/particles/grains/position/value", k, dims);
  const std::size_t n = pos.size() / 3;
  VtkFile v;
  std::string pd = v.array("radius", "Float64", 1, radius) + v.array("id", "Int64", 1, id);
  for (const auto& name : fields) {
    const auto row = read_row(f, "/particles/grains/" + name + "/value", k, dims);
    pd += v.array(name, "Float64", dims.size() == 3 ? 3 : 1, row);
  }
  std::vector<std::int64_t> conn(n), offs(n);
  std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX
  for (std::size_t i = 0; i < n; ++i) conn[i] = static_cast<std::int64_t>(i), offs[i] = i + 1;
  const std::string points = v.array("Points", "Float64", 3, pos);
  const std::string cells = v.array("connectivity", "Int64", 1, conn) +
                            v.array("offsets", "Int64", 1, offs) +
                            v.array("types", "UInt8", 1, types);
  return v.finish("UnstructuredGrid",
                  fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n<PointData "
                              "Scalars=\"radius\">\n{}</PointData>\n<Points>\n{}</Points>\n"
                              "<Cells>\n{}</Cells>\n</Piece>\n",
                              n, n, pd, points, cells));
}

std::string surface_vtp(const std::vector<double>& vertices,
                        const std::vector<std::int64_t>& triangles,
                        const std::vector<std::int64_t>& cell_data, const std::string& cell_name,
                        int corners) {
  VtkFile v;
  const std::size_t cells = triangles.size() / corners;
  std::vector<std::int64_t> offs(cells);
  for (std::size_t c = 0; c < cells; ++c) offs[c] = static_cast<std::int64_t>((c + 1) * corners);
  const std::string cd = cell_data.empty() ? "" : v.array(cell_name, "Int64", 1, cell_data);
  const std::string points = v.array("Points", "Float64", 3, vertices);
  const std::string polys =
      v.array("connectivity", "Int64", 1, triangles) + v.array("offsets", "Int64", 1, offs);
  return v.finish("PolyData",
                  fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfPolys=\"{}\">\n<CellData>\n{}"
                              "</CellData>\n<Points>\n{}</Points>\n<Polys>\n{}</Polys>\n"
                              "</Piece>\n",
                              vertices.size() / 3, cells, cd, points, polys));
}

}  // namespace

VtkExport export_vtk(const std::string& run_h5, const std::string& pvd_path) {
  Handle f = open_file(run_h5);
  if (!exists(f, "/particles/grains/position/value"))
    throw IoError(run_h5 +
                  ": holds no grain snapshots (/particles/grains/position); a run writes them "
                  "every output.snapshot_interval");
  VtkExport out;
  out.pvd = pvd_path;
  const auto times = read_doubles(f, "/particles/grains/position/time");
  out.snapshots = times.size();
  const auto radius = read_doubles(f, "/particles/grains/radius");
  out.grains = radius.size();
  std::vector<std::int64_t> id = exists(f, "/particles/grains/id")
                                     ? read_ints(f, "/particles/grains/id")
                                     : std::vector<std::int64_t>(radius.size());
  std::vector<std::string> fields;
  for (const char* name : {"velocity", "angular_velocity", "force", "coordination"})
    if (exists(f, std::string("/particles/grains/") + name + "/value")) fields.emplace_back(name);
  fs::path pvd(pvd_path);
  const fs::path dir = pvd.parent_path() / (pvd.stem().string() + "_vtk");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot create: " + ec.message());
  std::string datasets;
  // Bodies: /visual/<name>/{vertices (time series), triangles, segment}.
  if (exists(f, "/visual"))
    for (const auto& link : link_names(open_group(f, "/visual")))
      if (link.find('/') == std::string::npos) out.bodies.push_back(link);
  std::vector<double> body_times;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string name = fmt::format("grains_{:06d}.vtu", k);
    write_text_atomic((dir / name).string(), grains_vtu(f, k, radius, id, fields));
    datasets +=
        fmt::format("<DataSet timestep=\"{:.17g}\" part=\"0\" name=\"grains\" file=\"{}/{}\"/>\n",
                    times[k], dir.filename().string(), name);
  }
  int part = 1;
  for (const auto& b : out.bodies) {
    const std::string g = "/visual/" + b;
    const auto tri = read_ints(f, g + "/triangles");
    const auto seg =
        exists(f, g + "/segment") ? read_ints(f, g + "/segment") : std::vector<std::int64_t>{};
    const auto bt = read_doubles(f, g + "/vertices/time");
    for (std::size_t k = 0; k < bt.size(); ++k) {
      std::vector<hsize_t> dims;
      const auto verts = read_row(f, g + "/vertices/value", k, dims);
      const std::string name = fmt::format("{}_{:06d}.vtp", b, k);
      write_text_atomic((dir / name).string(), surface_vtp(verts, tri, seg, "segment", 3));
      datasets +=
          fmt::format("<DataSet timestep=\"{:.17g}\" part=\"{}\" name=\"{}\" file=\"{}/{}\"/>\n",
                      bt[k], part, b, dir.filename().string(), name);
    }
    ++part;
  }
  if (exists(f, "/particles/grains/box/edges")) {
    const auto L = read_doubles(f, "/particles/grains/box/edges");
    std::vector<double> corners;
    const double xs[4] = {0, L[0], L[0], 0}, ys[4] = {0, 0, L[1], L[1]};
    for (const double z : {0.0, L[2]})
      for (int c = 0; c < 4; ++c) corners.insert(corners.end(), {xs[c], ys[c], z});
    const std::vector<std::int64_t> quads{0, 1, 2, 3, 0, 1, 5, 4, 1, 2,
                                          6, 5, 2, 3, 7, 6, 3, 0, 4, 7};
    write_text_atomic((dir / "container.vtp").string(), surface_vtp(corners, quads, {}, "", 4));
    for (const double t : times)
      datasets += fmt::format(
          "<DataSet timestep=\"{:.17g}\" part=\"{}\" name=\"container\" "
          "file=\"{}/container.vtp\"/>\n",
          t, part, dir.filename().string());
  }
  write_text_atomic(pvd_path,
                    "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" "
                    "version=\"1.0\" byte_order=\"LittleEndian\">\n<Collection>\n" +
                        datasets + "</Collection>\n</VTKFile>\n");
  return out;
}

}  // namespace sandfish::io
