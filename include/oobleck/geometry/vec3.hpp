// Small fixed-size vector and matrix types used throughout oobleck (Eigen aliases).
// Not a geometry library: boxes, images and pairs live in box.hpp and pair_list.hpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace oobleck {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec3i = Eigen::Vector3i;

template <class T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3T = Eigen::Matrix<T, 3, 3>;

// Value of a plain double or of an Eigen AutoDiffScalar (for regime decisions).
inline double value_of(double x) { return x; }
template <class T>
double value_of(const T& x) {
  return x.value();
}

}  // namespace oobleck
