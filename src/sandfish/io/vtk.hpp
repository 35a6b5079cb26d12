#pragma once
// VTK output for users without XDMF habits: a run's snapshots (run.h5) as
// VTK XML files that ParaView, VisIt and VTK's own readers open directly:
//   OUT.pvd                          the time series (ParaView: File > Open)
//   OUT_vtk/grains_<k>.vtu           grain points (vertex cells): radius,
//                                    velocity, angular_velocity, id, and
//                                    force and coordination where the run
//                                    wrote them (output.snapshot_fields)
//   OUT_vtk/<body>_<k>.vtp           each body's triangulated surface
//                                    (swimmer segments, a drag rod), cells
//                                    carrying their segment
//   OUT_vtk/container.vtp            the floor and four side walls
// Written by hand (XML with raw appended binary, UInt64 headers), not
// through libvtk: Debian 12's libvtk9-dev conflicts with python3-paraview
// and pulls a JDK, GDAL and MPI HDF5 (docs/interchange.md).
#include <string>
#include <vector>

namespace sandfish::io {

struct VtkExport {
  std::string pvd;
  std::size_t snapshots = 0, grains = 0;
  std::vector<std::string> bodies;
};

// Writes the files above from a finished run's run.h5 (each atomically, the
// .pvd last). Throws IoError naming the file when it holds no snapshots.
VtkExport export_vtk(const std::string& run_h5, const std::string& pvd_path);

}  // namespace sandfish::io
