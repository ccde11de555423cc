// Basic numeric types of cspm: fixed-size vectors and matrices per dimension (Eigen).
// Positions and velocities of all particles are stored as Dim x N matrices (one column each).
#pragma once

#include <Eigen/Core>
#include <cstddef>

namespace cspm {

using Index = std::ptrdiff_t;

template <int Dim>
using Vec = Eigen::Matrix<double, Dim, 1>;

template <int Dim>
using Mat = Eigen::Matrix<double, Dim, Dim>;

template <int Dim>
using Points = Eigen::Matrix<double, Dim, Eigen::Dynamic>;

using Scalars = Eigen::VectorXd;

}  // namespace cspm
