#pragma once
// Structured tet meshes for the volume tests: every cube of an n x n x n grid split into the 6 tets
// around its main diagonal (Kuhn / Freudenthal), all of positive volume.
#include <algorithm>
#include <array>

#include "core/mesh.h"

namespace polyhex::test {

/// Grid of [0, n*h]^3 with (n+1)^3 vertices, vertex (i,j,k) at index i + (n+1)(j + (n+1)k), 6 n^3 tets.
inline TetMesh tet_grid(int n, double h = 1.0) {
  TetMesh m;
  const int p = n + 1;
  auto id = [p](int i, int j, int k) { return i + p * (j + p * k); };
  m.V.resize(p * p * p, 3);
  for (int k = 0; k < p; ++k)
    for (int j = 0; j < p; ++j)
      for (int i = 0; i < p; ++i) m.V.row(id(i, j, k)) << h * i, h * j, h * k;
  m.T.resize(6 * n * n * n, 4);
  int t = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        std::array<int, 3> axis = {0, 1, 2};
        do {
          std::array<int, 3> c = {i, j, k};
          std::array<int, 4> tet;
          tet[0] = id(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[static_cast<size_t>(axis[static_cast<size_t>(s)])];
            tet[static_cast<size_t>(s) + 1] = id(c[0], c[1], c[2]);
          }
          const double vol = tet_signed_volume(m.V.row(tet[0]), m.V.row(tet[1]), m.V.row(tet[2]), m.V.row(tet[3]));
          if (vol < 0) std::swap(tet[1], tet[2]);
          m.T.row(t++) << tet[0], tet[1], tet[2], tet[3];
        } while (std::next_permutation(axis.begin(), axis.end()));
      }
  return m;
}

/// The corner tet of the unit cube: (0,0,0), e1, e2, e3; volume 1/6.
inline TetMesh corner_tet() {
  TetMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.T.resize(1, 4);
  m.T << 0, 1, 2, 3;
  return m;
}

/// Index of grid vertex (i, j, k) of tet_grid(n).
inline int grid_vertex(int n, int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); }

/// Total signed volume of the tets of `m`.
inline double total_volume(const TetMesh& m) {
  double sum = 0;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    sum += tet_signed_volume(m.V.row(m.T(t, 0)), m.V.row(m.T(t, 1)), m.V.row(m.T(t, 2)), m.V.row(m.T(t, 3)));
  return sum;
}

}  // namespace polyhex::test
