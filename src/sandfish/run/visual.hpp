#pragma once
// A body at a grain snapshot: the H5MD particle group /particles/<name>
// (per segment: position of its centre of mass, orientation as a unit
// quaternion (w, x, y, z) of the rotation from the segment frame to the world,
// velocity, force and torque from the grains) and its surface for ParaView,
// /visual/<name>: the world positions of every segment prism's vertices (a
// time series), and, written once, the triangles (fans of the prism faces)
// and the segment each triangle belongs to. io/xdmf.hpp draws them.
#include <string>
#include <vector>

#include "sandfish/contact/body_layer.hpp"
#include "sandfish/io/h5md.hpp"

namespace sandfish::run {

void record_body(io::H5mdFile& h5, const std::string& name,
                 const std::vector<contact::Prism>& prisms,
                 const std::vector<contact::SegmentPose>& poses,
                 const std::vector<contact::SegmentLoad>& loads, std::int64_t step, double t);

// The unit quaternion (w, x, y, z) of a segment frame whose axes are R's.
std::array<double, 4> quaternion(const std::array<contact::V3, 3>& R);

}  // namespace sandfish::run
