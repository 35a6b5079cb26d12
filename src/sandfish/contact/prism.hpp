#pragma once
// Exact sphere-against-segment geometry for the body-grain contact layer: a
// body segment is a convex prism, the hull of its two end sections (convex
// polygons with matched vertices, scripts/make_meshes.py and
// body::segment_body). closest() finds the nearest point of its surface to a
// grain centre, on a face, an edge or a corner, and handles a centre inside
// the segment (the nearest face, a negative distance). Each contact is tagged
// with the face kind it touches.
#include <array>
#include <vector>

#include "sandfish/body/segments.hpp"

namespace sandfish::contact {

using V3 = std::array<double, 3>;

enum class FaceKind { Side, TopBottom, TailCap, SnoutCap, Joint };

struct Prism {
  struct Face {
    V3 normal{0, 0, 0};    // outward unit normal
    double offset = 0;     // plane: normal . x = offset
    std::vector<int> idx;  // vertex indices, counter-clockwise seen from outside
    FaceKind kind;
  };
  std::vector<V3> verts;
  std::vector<Face> faces;
  std::vector<std::array<int, 2>> edges;
};

// The prism of segment k of a body, in the segment frame: origin at the
// segment's centre of mass, x along the body axis. End caps are TailCap /
// SnoutCap on the body's ends and Joint between segments.
Prism segment_prism(const body::SegmentedBody& b, int k);

struct Closest {
  V3 point;         // nearest surface point
  V3 normal;        // unit, from the surface towards the centre (outward)
  double distance;  // signed: < 0 when the centre is inside
  FaceKind kind;    // the face the point lies on (for an edge or corner: the most facing one)
};

Closest closest(const Prism& p, const V3& centre);

// The largest signed distance of centre from the prism's face planes: the
// distance closest() finds is never less (the prism is convex), so a sphere
// whose radius this exceeds cannot touch it (closest()'s first loop, alone).
double plane_distance(const Prism& p, const V3& centre);

}  // namespace sandfish::contact
