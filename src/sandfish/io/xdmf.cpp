#include "sandfish/io/xdmf.hpp"

#include <fmt/format.h>

namespace sandfish::io {

std::string xdmf_text(const std::string& h5, std::size_t n, const std::vector<double>& times) {
  const std::size_t nt = times.size();
  std::string s =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  auto slab = [&](std::size_t k, const std::string& what, int comps) {
    return fmt::format(
        "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"{n} {c}\" Type=\"HyperSlab\">\n"
        "      <DataItem Dimensions=\"3 3\" Format=\"XML\">{k} 0 0 1 1 1 1 {n} {c}</DataItem>\n"
        "      <DataItem Dimensions=\"{nt} {n} {c}\" NumberType=\"Float\" Precision=\"8\" "
        "Format=\"HDF\">{h5}:/particles/grains/{w}/value</DataItem>\n"
        "     </DataItem>\n",
        fmt::arg("n", n), fmt::arg("c", comps), fmt::arg("k", k), fmt::arg("nt", nt),
        fmt::arg("h5", h5), fmt::arg("w", what));
  };
  for (std::size_t k = 0; k < nt; ++k) {
    s += fmt::format("   <Grid Name=\"t{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n", k,
                     times[k]);
    s += fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", n);
    s += "    <Geometry GeometryType=\"XYZ\">\n" + slab(k, "position", 3) + "    </Geometry>\n";
    s += "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n" +
         slab(k, "velocity", 3) + "    </Attribute>\n";
    s += fmt::format(
        "    <Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        "     <DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" "
        "Format=\"HDF\">{}:/particles/grains/radius</DataItem>\n    </Attribute>\n",
        n, h5);
    s += "   </Grid>\n";
  }
  s += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return s;
}

}  // namespace sandfish::io
