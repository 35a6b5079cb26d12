#pragma once
// XDMF sidecar so ParaView opens the grain snapshots of an H5MD file: a
// temporal collection of Polyvertex grids whose geometry and attributes are
// hyperslabs of /particles/grains/{position,velocity}/value.
#include <string>
#include <vector>

namespace sandfish::io {
// h5_name: the HDF5 file name as seen from the XDMF file's folder.
std::string xdmf_text(const std::string& h5_name, std::size_t n_grains,
                      const std::vector<double>& times);
}  // namespace sandfish::io
