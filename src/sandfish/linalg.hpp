#pragma once
// Small-vector algebra outside the vectorised kernels, on Eigen: the
// library's vectors stay std::array<double, 3> (they go to HDF5 and JSON as
// they are) and are viewed as Eigen vectors where algebra is done.
#include <Eigen/Dense>
#include <array>

namespace sandfish {

using Vec3 = std::array<double, 3>;

inline Eigen::Map<const Eigen::Vector3d> eig(const Vec3& v) {
  return Eigen::Map<const Eigen::Vector3d>(v.data());
}

inline Vec3 arr3(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

inline Vec3 cross(const Vec3& a, const Vec3& b) { return arr3(eig(a).cross(eig(b))); }

inline double dot(const Vec3& a, const Vec3& b) { return eig(a).dot(eig(b)); }

}  // namespace sandfish
