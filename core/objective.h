#pragma once
// The smooth objective that the gradient-based minimizers take.
#include <Eigen/Core>
#include <functional>

namespace polyhex {

/// Value of the objective at x; writes its gradient (same size as x) into `grad`. Values may be
/// +infinity or NaN outside the domain; line searches then backtrack.
using Objective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd& grad)>;

}  // namespace polyhex
