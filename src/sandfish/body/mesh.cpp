#include "sandfish/body/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <map>

#include "sandfish/errors.hpp"

namespace sandfish::body {

Mesh load_mesh(const std::string& path, double scale, double min_size, double max_size) {
  if (!std::filesystem::is_regular_file(path)) throw IoError(path + ": mesh file not found");
  // A body's mesh is a few thousand triangles; a huge file is not one.
  if (std::filesystem::file_size(path) > (256u << 20))
    throw IoError(path + ": the mesh file is larger than 256 MiB; a body mesh is far smaller");
  Assimp::Importer importer;
  const aiScene* sc =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices);
  if (!sc)
    throw IoError(path + ": cannot read mesh (empty, or not a mesh format assimp knows): " +
                  importer.GetErrorString());
  Mesh m;
  for (unsigned k = 0; k < sc->mNumMeshes; ++k) {
    const aiMesh* am = sc->mMeshes[k];
    const auto base = static_cast<unsigned>(m.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v)
      m.vertices.push_back(
          {scale * am->mVertices[v].x, scale * am->mVertices[v].y, scale * am->mVertices[v].z});
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      m.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  if (m.triangles.empty()) throw IoError(path + ": the mesh has no triangles");
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    for (const double x : m.vertices[i])
      if (!std::isfinite(x) || std::abs(x) > 1e6)
        throw IoError(
            fmt::format("{}: vertex {} is [{}, {}, {}] after scale {:g}: not a finite "
                        "position of a body (|x| <= 1e6 m)",
                        path, i + 1, m.vertices[i][0], m.vertices[i][1], m.vertices[i][2], scale));
  // Closed: every edge is shared by exactly two triangles (vertices merged by position).
  std::map<V3, unsigned> unique;
  std::vector<unsigned> canon(m.vertices.size());
  for (size_t i = 0; i < m.vertices.size(); ++i)
    canon[i] = unique.emplace(m.vertices[i], static_cast<unsigned>(unique.size())).first->second;
  std::map<std::pair<unsigned, unsigned>, int> edges;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) {
      unsigned a = canon[t[e]], b = canon[t[(e + 1) % 3]];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [e, n] : edges)
    if (n != 2)
      throw IoError(fmt::format(
          "{}: the mesh is not closed: an edge is shared by {} triangles (a body needs a "
          "watertight surface)",
          path, n));
  m.lo = {1e300, 1e300, 1e300};
  m.hi = {-1e300, -1e300, -1e300};
  for (const auto& v : m.vertices)
    for (int d = 0; d < 3; ++d) {
      m.lo[d] = std::min(m.lo[d], v[d]);
      m.hi[d] = std::max(m.hi[d], v[d]);
    }
  for (const auto& t : m.triangles) {
    const V3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    m.volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) /
                6.0;
  }
  if (m.volume <= 0)
    throw IoError(path + ": the mesh's faces point inward (negative volume); flip the winding");
  const double len = m.hi[0] - m.lo[0];
  if (len < min_size || len > max_size) {
    const double fit = std::sqrt(min_size * max_size) / (len / scale);
    throw IoError(fmt::format(
        "{}: the mesh is {:.4g} m long along x after scale {:g}, outside the plausible {:g} to "
        "{:g} m; if the file is in other units set scale (e.g. scale: {:.3g}, or 0.001 for "
        "millimetres, 0.01 for centimetres)",
        path, len, scale, min_size, max_size, fit));
  }
  return m;
}

Section polygon_properties(std::vector<V2> pts) {
  Section s;
  // Convex hull (Andrew's monotone chain), counter-clockwise.
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end(),
                        [](const V2& a, const V2& b) {
                          return std::abs(a[0] - b[0]) < 1e-12 && std::abs(a[1] - b[1]) < 1e-12;
                        }),
            pts.end());
  if (pts.size() < 3) return s;
  // Points within rounding of a hull edge are dropped, not kept as extra
  // corners: a slice just inside an end cap crosses the side triangles'
  // diagonals next to their corners, on the outline's edges to within
  // rounding. tol is far below any genuine corner's turn (a 64-gon's is
  // ~4e-6 of its size squared).
  double ext = 0;
  for (const auto& p : pts) ext = std::max({ext, std::abs(p[0]), std::abs(p[1])});
  const double tol = 1e-10 * ext * ext;
  auto cross = [](const V2& o, const V2& a, const V2& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<V2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= tol) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= tol) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  s.polygon = h;
  // Area moments by the shoelace formulas (y = first coordinate, z = second).
  double A = 0, Sy = 0, Sz = 0, Iyy0 = 0, Izz0 = 0, Iyz0 = 0;
  double ylo = 1e300, yhi = -1e300, zlo = 1e300, zhi = -1e300;
  for (size_t i = 0; i < h.size(); ++i) {
    const V2& p = h[i];
    const V2& q = h[(i + 1) % h.size()];
    const double c = p[0] * q[1] - q[0] * p[1];
    A += c / 2;
    Sy += (p[0] + q[0]) * c / 6;                                 // int y dA
    Sz += (p[1] + q[1]) * c / 6;                                 // int z dA
    Izz0 += (p[0] * p[0] + p[0] * q[0] + q[0] * q[0]) * c / 12;  // int y^2
    Iyy0 += (p[1] * p[1] + p[1] * q[1] + q[1] * q[1]) * c / 12;  // int z^2
    Iyz0 += (p[0] * q[1] + 2 * p[0] * p[1] + 2 * q[0] * q[1] + q[0] * p[1]) * c / 24;
    ylo = std::min(ylo, p[0]);
    yhi = std::max(yhi, p[0]);
    zlo = std::min(zlo, p[1]);
    zhi = std::max(zhi, p[1]);
  }
  s.area = A;
  s.centroid = {Sy / A, Sz / A};
  s.Izz = Izz0 - A * s.centroid[0] * s.centroid[0];
  s.Iyy = Iyy0 - A * s.centroid[1] * s.centroid[1];
  s.Iyz = Iyz0 - A * s.centroid[0] * s.centroid[1];
  s.width = yhi - ylo;
  s.height = zhi - zlo;
  return s;
}

Section section(const Mesh& m, double x) {
  std::vector<V2> pts;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) {
      const V3& a = m.vertices[t[e]];
      const V3& b = m.vertices[t[(e + 1) % 3]];
      const double da = a[0] - x, db = b[0] - x;
      if (da == 0) pts.push_back({a[1], a[2]});
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) {
        const double u = da / (da - db);
        pts.push_back({a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])});
      }
    }
  return polygon_properties(pts);
}

}  // namespace sandfish::body
