#pragma once
// XDMF sidecar so ParaView opens a run with the reader it picks by default
// (Xdmf3) and with the legacy one: for every snapshot, a Polyvertex grid of
// the grains (position, velocity, angular velocity, radius, id), each body
// as its triangulated surface (swimmer segments, a drag rod: vertices per
// snapshot, cells coloured by segment), and the container's walls.
//
// Neither reader takes the same slice of an H5MD time series the same way
// (Xdmf3 reads XDMF hyperslabs as empty arrays), so each snapshot's slice is
// an HDF5 virtual dataset, /xdmf/<group>/<field>_<k>, mapping
// /particles/grains/<field>/value[k] (or /visual/<body>/vertices/value[k])
// without copying it; both readers see a plain dataset.
#include <hdf5.h>

#include <array>
#include <string>
#include <vector>

namespace sandfish::io {

struct XdmfBody {
  std::string name;          // /visual/<name>
  std::size_t vertices = 0;  // per snapshot
  std::size_t triangles = 0;
};

struct XdmfLayout {
  std::string h5;  // the HDF5 file's name as seen from the XDMF file's folder
  std::size_t grains = 0;
  std::vector<double> times;  // the snapshots'
  std::vector<std::string>
      grain_fields;  // 3-vector time series in /particles/grains besides position
  std::vector<std::string> grain_scalars;  // scalar ones (coordination)
  std::vector<XdmfBody> bodies;
  std::array<double, 3> container{0, 0, 0};  // 0: no walls drawn
};

// What an open run file holds for the sidecar (snapshot times from the
// caller), and the virtual datasets it needs, written into the file.
XdmfLayout xdmf_layout(hid_t file, const std::string& h5_name, std::size_t grains,
                       const std::vector<double>& times);
void write_xdmf_views(hid_t file, const XdmfLayout& layout);
std::string xdmf_text(const XdmfLayout& layout);

}  // namespace sandfish::io
