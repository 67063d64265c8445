// Every number and vector type of the DEM, named once. Dimension is a template
// parameter everywhere; vectors are Eigen fixed-size so 2D does no z work.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cstdint>

namespace forcenet::dem {

using Real = double;  // every dimensionless physical quantity (units of units.hpp)

template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;

// Angular velocity and torque: a scalar (about z) in 2D, a vector in 3D.
template <int D>
using Spin = Eigen::Matrix<Real, D == 2 ? 1 : 3, 1>;

}  // namespace forcenet::dem
