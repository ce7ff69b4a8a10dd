#pragma once
#include <stdexcept>

namespace polyhex {

/// Root of the one exception hierarchy of polyhex. Messages say what and where.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Input that cannot be used: unreadable, malformed, open, non-manifold, NaN, bad index (exit 2).
struct InvalidInput : Error {
  using Error::Error;
};
/// Valid input on which a meshing stage failed (exit 3).
struct MeshingError : Error {
  using Error::Error;
};
/// A linear solver failed (not positive definite, out of memory).
struct SolverError : Error {
  using Error::Error;
};
/// A file could not be read or written (missing directory, permissions, disk full) (exit 2).
struct IoError : Error {
  using Error::Error;
};

}  // namespace polyhex
