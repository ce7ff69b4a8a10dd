#pragma once
// The map of every surface patch onto its polycube facet.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/mesh.h"
#include "surface/polycube_domain.h"
#include "surface/surface_layout.h"

namespace polyhex {

struct PatchMapResult {
  Eigen::MatrixX3d U;            ///< #V image of every layout vertex, on the domain
  int positive_weight_patches = 0;  ///< patches where the cotangent map folded and positive weights replaced it
  int reweighted_patches = 0;       ///< patches whose crushed triangles were relieved by stretch reweighting
  std::vector<char> cotangent;      ///< #P: the patch's map is the plain cotangent one (neither of the above)
};

/// Patch maps already computed, by a hash of everything a patch map depends on (its triangles'
/// positions in order and its boundary values), so that re-mapping a layout in which only a few
/// patches changed solves only those (the corner optimization's evaluations).
class PatchMapCache {
 public:
  struct Entry {
    Eigen::MatrixX3d interior;  ///< images of the patch's interior vertices, in first-use order
    bool positive_weights = false, reweighted = false;
  };
  const Entry* find(uint64_t key) const;
  void insert(uint64_t key, Entry entry);
  int hits = 0, misses = 0;

 private:
  std::unordered_map<uint64_t, Entry> entries_;
};

/// Each path is mapped to its polycube edge by arc length; the interior of each patch by a discrete
/// harmonic map onto its rectangle (cotangent weights, one CHOLMOD factorization per patch, the
/// coordinates solved together). A patch whose cotangent map folds a triangle is mapped again with
/// the cotangent weights clamped positive, which is bijective onto the convex rectangle (Floater
/// 2003; the layout leaves no edge between two boundary vertices inside a patch).
/// @throws MeshingError if a triangle is still folded (a bug).
/// With a cache, patches found in it are not solved again and the others are added to it.
PatchMapResult map_patches(const SurfaceLayout& layout, const PolycubeDomain& domain, PatchMapCache* cache = nullptr);

/// Triangles whose image faces against (or along, with zero area) their facet's outward axis.
int flipped_triangles(const SurfaceLayout& layout, const PolycubeDomain& domain, const Eigen::MatrixX3d& U);

/// Triangles whose image area is at most 1e-14 diag^2 (diag: of the images' bounding box), as
/// ../shared/checks/mapcheck.py counts them: crushed by the crowding of harmonic maps.
int degenerate_images(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& U);

/// Area-weighted means of the Tarini et al. distortions of CONTRACT.md, the domain scaled to the
/// surface's area; per-triangle values in `angle` and `area` when given.
struct Distortion {
  double angle = 0, area = 0;
  Eigen::VectorXd per_triangle_angle, per_triangle_area;
};
Distortion map_distortion(const TriMesh& surface, const Eigen::MatrixX3d& U);

}  // namespace polyhex
