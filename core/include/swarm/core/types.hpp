#pragma once
// Named Eigen aliases used across swarm. Fixed sizes wherever the size is known.
#include <Eigen/Core>
#include <Eigen/Dense>

namespace swarm {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;

// State of the information dynamics, eq. (7): s = [z, grad z] at the formation centre.
using State2 = Eigen::Matrix<double, 3, 1>;  // 2D field: [z, dz/dx, dz/dy]
using State3 = Eigen::Matrix<double, 4, 1>;  // 3D field: [z, dz/dx, dz/dy, dz/dz]
using Cov2 = Eigen::Matrix<double, 3, 3>;
using Cov3 = Eigen::Matrix<double, 4, 4>;

// Sizes that depend on the number of agents N.
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Mat2X = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

}  // namespace swarm
