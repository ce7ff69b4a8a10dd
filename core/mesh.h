#pragma once
// The mesh types of polyhex: plain arrays in double, named by element kind.
// Conventions (tested in tests/core/mesh_test.cpp):
//  - TriMesh: triangles counter-clockwise seen from outside, so a closed surface has positive
//    signed volume (outward normals).
//  - TetMesh: tet (a, b, c, d) has positive volume: dot(b - a, cross(c - a, d - a)) > 0
//    (VTK_TETRA order).
//  - HexMesh: VTK_HEXAHEDRON order: 0-1-2-3 the bottom face counter-clockwise seen from above,
//    4-5-6-7 the top face above them, so the unit cube is
//    (0,0,0) (1,0,0) (1,1,0) (0,1,0) (0,0,1) (1,0,1) (1,1,1) (0,1,1).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace polyhex {

using HexArray = Eigen::Matrix<int, Eigen::Dynamic, 8>;

struct TriMesh {
  Eigen::MatrixX3d V;  ///< #V x 3 positions
  Eigen::MatrixX3i F;  ///< #F x 3 vertex indices, outward and counter-clockwise
};

struct TetMesh {
  Eigen::MatrixX3d V;  ///< #V x 3 positions
  Eigen::MatrixX4i T;  ///< #T x 4 vertex indices, positive volume
};

struct HexMesh {
  Eigen::MatrixX3d V;  ///< #V x 3 positions
  HexArray H;          ///< #H x 8 vertex indices, VTK_HEXAHEDRON order
};

/// Signed volume of tet (a, b, c, d): positive for the TetMesh convention.
double tet_signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                         const Eigen::Vector3d& d);

/// The edges of tet t of (X, T) from its vertex 0, as columns (X: positions row by row, #V x 3):
/// its determinant is 6 times the tet's signed volume.
template <class Positions>
Eigen::Matrix3d tet_edge_matrix(const Positions& X, const Eigen::MatrixX4i& T, Eigen::Index t) {
  Eigen::Matrix3d E;
  const Eigen::Vector3d p0 = X.row(T(t, 0));
  for (int k = 0; k < 3; ++k) E.col(k) = X.row(T(t, k + 1)).transpose() - p0;
  return E;
}

/// tet_signed_volume() over the cube of the tet's longest edge (0 for a point): 1/(6 sqrt 2) for a
/// regular tet, about 0 for a sliver; the scale-free flatness test of the volume stage.
double tet_relative_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                           const Eigen::Vector3d& d);

/// Signed volume enclosed by a closed triangle surface (divergence theorem); positive when outward.
double signed_volume(const TriMesh& mesh);

/// Total surface area.
double surface_area(const TriMesh& mesh);

/// Length of the diagonal of the axis-aligned bounding box of V (0 for no vertex).
double bounding_box_diagonal(const Eigen::MatrixX3d& V);

/// Half the cotangents of the angles at the corners 0, 1, 2 of triangle t: the P1 Laplacian's
/// weights of the edges opposite them (a degenerate triangle gives huge values, never NaN).
Eigen::Vector3d half_cotangents(const TriMesh& mesh, Eigen::Index t);

/// Closest point of triangle abc to p, as barycentric coordinates (Ericson, Real-Time Collision
/// Detection 5.1.5).
Eigen::Vector3d closest_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c);

}  // namespace polyhex
