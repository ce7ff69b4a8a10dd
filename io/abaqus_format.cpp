// Abaqus .inp: nodes and C3D4 / C3D8 elements, 1-based, in VTK vertex order (as meshio writes them).
#include "core/error.h"
#include "io/atomic_file.h"
#include "io/mesh_io.h"

namespace polyhex {

void write_abaqus(const std::string& path, const VolumeMesh& mesh) {
  check_volume_mesh(mesh, path);
  const Eigen::Index nv = mesh.V.rows(), nt = mesh.T.rows(), nh = mesh.H.rows();
  AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "*HEADING\npolyhex volume mesh\n*NODE\n";
  for (Eigen::Index i = 0; i < nv; ++i)
    out << i + 1 << ", " << mesh.V(i, 0) << ", " << mesh.V(i, 1) << ", " << mesh.V(i, 2) << '\n';
  // Element numbers run on across the two element sets, as Abaqus needs them unique.
  if (nt > 0) {
    out << "*ELEMENT, TYPE=C3D4, ELSET=TETS\n";
    for (Eigen::Index c = 0; c < nt; ++c) {
      out << c + 1;
      for (int k = 0; k < 4; ++k) out << ", " << mesh.T(c, k) + 1;
      out << '\n';
    }
  }
  if (nh > 0) {
    out << "*ELEMENT, TYPE=C3D8, ELSET=HEXES\n";
    for (Eigen::Index c = 0; c < nh; ++c) {
      out << nt + c + 1;
      for (int k = 0; k < 8; ++k) out << ", " << mesh.H(c, k) + 1;
      out << '\n';
    }
  }
  file.commit();
}

}  // namespace polyhex
