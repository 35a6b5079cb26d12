#include "sandfish/io/xdmf.hpp"

#include <fmt/format.h>

#include "sandfish/errors.hpp"
#include "sandfish/io/h5.hpp"

namespace sandfish::io {

namespace {
// Dimensions of a dataset, or empty when absent.
std::vector<hsize_t> dims_of(hid_t file, const std::string& path) {
  if (!exists(file, path)) return {};
  Handle ds(H5Dopen2(file, path.c_str(), H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(ds), H5Sclose);
  std::vector<hsize_t> d(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  return d;
}

// /xdmf/<group>/<field>_<k> = src[k] (src: T x ...), a virtual dataset.
void slice_view(hid_t file, const std::string& name, const std::string& src, hsize_t k,
                const std::vector<hsize_t>& sd) {
  std::vector<hsize_t> vd(sd.begin() + 1, sd.end()), start(sd.size(), 0), count = sd;
  start[0] = k;
  count[0] = 1;
  Handle vspace(H5Screate_simple(static_cast<int>(vd.size()), vd.data(), nullptr), H5Sclose);
  Handle sspace(H5Screate_simple(static_cast<int>(sd.size()), sd.data(), nullptr), H5Sclose);
  H5Sselect_hyperslab(sspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl, 1);
  if (H5Pset_virtual(dcpl, vspace, ".", src.c_str(), sspace) < 0)
    throw IoError("HDF5: cannot map " + name + " onto " + src);
  Handle ds(H5Dcreate2(file, name.c_str(), H5T_IEEE_F64LE, vspace, lcpl, dcpl, H5P_DEFAULT),
            H5Dclose);
  if (!ds.valid()) throw IoError("HDF5: cannot create the view " + name + system_reason());
}

std::string item(std::size_t rows, int cols, const std::string& h5, const std::string& path) {
  return fmt::format(
      "     <DataItem Dimensions=\"{}{}\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">{}:{}</DataItem>\n",
      rows, cols > 1 ? " " + std::to_string(cols) : "", h5, path);
}
}  // namespace

XdmfLayout xdmf_layout(hid_t file, const std::string& h5_name, std::size_t grains,
                       const std::vector<double>& times) {
  XdmfLayout l;
  l.h5 = h5_name;
  l.grains = grains;
  l.times = times;
  for (const char* f : {"velocity", "angular_velocity", "force"})
    if (dims_of(file, std::string("/particles/grains/") + f + "/value").size() == 3)
      l.grain_fields.emplace_back(f);
  for (const char* f : {"coordination"})
    if (dims_of(file, std::string("/particles/grains/") + f + "/value").size() == 2)
      l.grain_scalars.emplace_back(f);
  if (const auto e = dims_of(file, "/particles/grains/box/edges"); e.size() == 1) {
    const auto v = read_doubles(file, "/particles/grains/box/edges");
    l.container = {v[0], v[1], v[2]};
  }
  if (exists(file, "/visual"))
    for (const auto& name : link_names(open_group(file, "/visual"))) {
      if (name.find('/') != std::string::npos) continue;
      const auto v = dims_of(file, "/visual/" + name + "/vertices/value");
      const auto t = dims_of(file, "/visual/" + name + "/triangles");
      if (v.size() == 3 && t.size() == 2 && v[0] == times.size())
        l.bodies.push_back({name, v[1], t[0]});
    }
  return l;
}

void write_xdmf_views(hid_t file, const XdmfLayout& l) {
  if (exists(file, "/xdmf")) H5Ldelete(file, "/xdmf", H5P_DEFAULT);  // a resumed run's
  for (hsize_t k = 0; k < l.times.size(); ++k) {
    std::vector<std::string> fields{"position"};
    fields.insert(fields.end(), l.grain_fields.begin(), l.grain_fields.end());
    fields.insert(fields.end(), l.grain_scalars.begin(), l.grain_scalars.end());
    for (const auto& f : fields) {
      const std::string src = "/particles/grains/" + f + "/value";
      slice_view(file, fmt::format("/xdmf/grains/{}_{}", f, k), src, k, dims_of(file, src));
    }
    for (const auto& b : l.bodies) {
      const std::string src = "/visual/" + b.name + "/vertices/value";
      slice_view(file, fmt::format("/xdmf/{}/vertices_{}", b.name, k), src, k, dims_of(file, src));
    }
  }
}

std::string xdmf_text(const XdmfLayout& l) {
  const std::size_t n = l.grains;
  std::string s =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t k = 0; k < l.times.size(); ++k) {
    s +=
        fmt::format("   <Grid Name=\"grains_{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n",
                    k, l.times[k]);
    s += fmt::format(
        "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
        "NodesPerElement=\"1\"/>\n",
        n);
    s += "    <Geometry GeometryType=\"XYZ\">\n" +
         item(n, 3, l.h5, fmt::format("/xdmf/grains/position_{}", k)) + "    </Geometry>\n";
    for (const auto& f : l.grain_fields)
      s +=
          fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Vector\" Center=\"Node\">\n", f) +
          item(n, 3, l.h5, fmt::format("/xdmf/grains/{}_{}", f, k)) + "    </Attribute>\n";
    for (const auto& f : l.grain_scalars)
      s +=
          fmt::format("    <Attribute Name=\"{}\" AttributeType=\"Scalar\" Center=\"Node\">\n", f) +
          item(n, 1, l.h5, fmt::format("/xdmf/grains/{}_{}", f, k)) + "    </Attribute>\n";
    s += "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
         item(n, 1, l.h5, "/particles/grains/radius") + "    </Attribute>\n";
    s += "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n" +
         fmt::format(
             "     <DataItem Dimensions=\"{}\" NumberType=\"Int\" Precision=\"8\" "
             "Format=\"HDF\">{}:/particles/grains/id</DataItem>\n",
             n, l.h5) +
         "    </Attribute>\n   </Grid>\n";
  }
  s += "  </Grid>\n";
  for (const auto& b : l.bodies) {
    s += fmt::format("  <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                     b.name);
    for (std::size_t k = 0; k < l.times.size(); ++k) {
      s += fmt::format(
          "   <Grid Name=\"{}_{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n"
          "    <Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n"
          "     <DataItem Dimensions=\"{} 3\" NumberType=\"Int\" Precision=\"8\" "
          "Format=\"HDF\">{}:/visual/{}/triangles</DataItem>\n    </Topology>\n",
          b.name, k, l.times[k], b.triangles, b.triangles, l.h5, b.name);
      s += "    <Geometry GeometryType=\"XYZ\">\n" +
           item(b.vertices, 3, l.h5, fmt::format("/xdmf/{}/vertices_{}", b.name, k)) +
           "    </Geometry>\n";
      s += fmt::format(
          "    <Attribute Name=\"segment\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          "     <DataItem Dimensions=\"{}\" NumberType=\"Int\" Precision=\"8\" "
          "Format=\"HDF\">{}:/visual/{}/segment</DataItem>\n    </Attribute>\n   </Grid>\n",
          b.triangles, l.h5, b.name);
    }
    s += "  </Grid>\n";
  }
  if (l.container[0] > 0) {
    // The floor and four side walls (open top), as five quadrilaterals; one
    // grid per snapshot (Xdmf3 drops a static grid beside temporal ones).
    const auto& L = l.container;
    std::string corners;
    for (const double z : {0.0, L[2]})
      corners += fmt::format("0 0 {z} {x} 0 {z} {x} {y} {z} 0 {y} {z} ", fmt::arg("x", L[0]),
                             fmt::arg("y", L[1]), fmt::arg("z", z));
    s += "  <Grid Name=\"container\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < l.times.size(); ++k)
      s += fmt::format(
          "   <Grid Name=\"container_{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n"
          "    <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"5\">\n"
          "     <DataItem Dimensions=\"5 4\" NumberType=\"Int\" Format=\"XML\">0 1 2 3 0 1 5 4 "
          "1 2 6 5 2 3 7 6 3 0 4 7</DataItem>\n    </Topology>\n"
          "    <Geometry GeometryType=\"XYZ\">\n"
          "     <DataItem Dimensions=\"8 3\" NumberType=\"Float\" Precision=\"8\" "
          "Format=\"XML\">{}</DataItem>\n    </Geometry>\n   </Grid>\n",
          k, l.times[k], corners);
    s += "  </Grid>\n";
  }
  s += " </Domain>\n</Xdmf>\n";
  return s;
}

}  // namespace sandfish::io
