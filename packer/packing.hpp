#pragma once
// The state every stage passes on: spheres in a box periodic in x and y, resting on the floor z = 0.
#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace porepack::packer {

using Vec3 = Eigen::Vector3d;

/// The simulation domain of Sec. III.A: lateral period X by Y (m), periodic in x and y; the floor is
/// the plane z = 0. `height` is the initial depth Z (m) of Eq. 3.3; it shrinks as the packing settles.
struct Domain {
  double size_x = 0;  ///< X (m), lateral period along x
  double size_y = 0;  ///< Y (m), lateral period along y
  double height = 0;  ///< Z (m), initial depth
};

/// One sphere: centre S_i = (x_i, y_i, z_i) (m) and radius r_i (m).
struct Sphere {
  Vec3 centre;
  double radius = 0;
};

/// A set of spheres in a domain.
struct Packing {
  Domain domain;
  std::vector<Sphere> spheres;
};

/// `x` wrapped into [0, period). Robust at the boundary: a value that rounds to `period` maps to 0,
/// so a sphere placed exactly on a periodic corner has one well-defined cell.
inline double wrap_periodic(double x, double period) {
  double w = std::fmod(x, period);
  if (w < 0) w += period;
  if (w >= period) w = 0;  // -tiny + period rounds up to period
  return w;
}

}  // namespace porepack::packer
