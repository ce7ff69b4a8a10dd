#include "polycube_seed.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <optional>

#include "core/error.h"
#include "surface/level_set.h"
#include "surface/staircase_simplification.h"

namespace polyhex {

Eigen::MatrixX3d Frame::to_local(const Eigen::MatrixX3d& X) const {
  return ((X.rowwise() - center.transpose()) * R) / scale;
}

Eigen::MatrixX3d Frame::to_world(const Eigen::MatrixX3d& X) const {
  return ((X * scale) * R.transpose()).rowwise() + center.transpose();
}

double axis_alignment(const TriMesh& surface, const Eigen::Matrix3d& R) {
  double aligned = 0, total = 0;
  for (Eigen::Index t = 0; t < surface.F.rows(); ++t) {
    const Eigen::Vector3d a = surface.V.row(surface.F(t, 0)), b = surface.V.row(surface.F(t, 1)),
                          c = surface.V.row(surface.F(t, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a);  // twice the area
    aligned += (R.transpose() * n).cwiseAbs().maxCoeff();
    total += n.norm();
  }
  return total > 0 ? aligned / total : 0;
}

Frame normalizing_frame(const TriMesh& surface, bool align) {
  Frame f;
  if (align) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    double total = 0;
    for (Eigen::Index t = 0; t < surface.F.rows(); ++t) {
      const Eigen::Vector3d a = surface.V.row(surface.F(t, 0)), b = surface.V.row(surface.F(t, 1)),
                            c = surface.V.row(surface.F(t, 2));
      const double area = 0.5 * (b - a).cross(c - a).norm();
      const Eigen::Vector3d g = (a + b + c) / 3;
      mean += area * g;
      // Exact second moment of a triangle: (area / 12) (9 g g^T + a a^T + b b^T + c c^T).
      second += area / 12.0 * (9 * g * g.transpose() + a * a.transpose() + b * b.transpose() + c * c.transpose());
      total += area;
    }
    if (total > 0) {
      mean /= total;
      const Eigen::Matrix3d cov = second / total - mean * mean.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      // Largest axis first; a right-handed frame.
      f.R.col(0) = eig.eigenvectors().col(2);
      f.R.col(1) = eig.eigenvectors().col(1);
      f.R.col(2) = f.R.col(0).cross(f.R.col(1));
      const double own = axis_alignment(surface, Eigen::Matrix3d::Identity());
      if (own >= kPartAlignment && own > axis_alignment(surface, f.R)) f.R.setIdentity();
    }
  }
  const Eigen::MatrixX3d rotated = surface.V * f.R;
  const Eigen::Vector3d lo = rotated.colwise().minCoeff(), hi = rotated.colwise().maxCoeff();
  f.center = f.R * (0.5 * (lo + hi));
  f.scale = std::max((hi - lo).maxCoeff(), std::numeric_limits<double>::min());
  return f;
}

namespace {

// A coarsening of a reference voxel set: per axis, the subset of its lattice planes that is kept.
class PlaneSimplifier {
 public:
  PlaneSimplifier(const VoxelSet& reference, int genus, bool untwist)
      : ref_(reference), genus_(genus), untwist_(untwist) {
    const Eigen::Vector3i n = ref_.dims;
    prefix_.assign(static_cast<size_t>((n.x() + 1) * (n.y() + 1) * (n.z() + 1)), 0);
    for (int k = 0; k < n.z(); ++k)
      for (int j = 0; j < n.y(); ++j)
        for (int i = 0; i < n.x(); ++i)
          P(i + 1, j + 1, k + 1) = ref_.at(i, j, k) + P(i, j + 1, k + 1) + P(i + 1, j, k + 1) + P(i + 1, j + 1, k) -
                                   P(i, j, k + 1) - P(i, j + 1, k) - P(i + 1, j, k) + P(i, j, k);
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i <= n[a]; ++i) kept_[a].push_back(i);
  }

  struct State {
    VoxelSet voxels;
    PolycubeDomain domain;
    long long mismatch = 0;  // reference cells whose occupancy differs
  };

  // The set for the current planes, or nothing if it loses the genus or one closed 2-manifold.
  std::optional<State> evaluate(const std::array<std::vector<int>, 3>& kept) const {
    State s;
    s.voxels = VoxelSet::uniform(Eigen::Vector3i(int(kept[0].size()) - 1, int(kept[1].size()) - 1, int(kept[2].size()) - 1));
    for (int a = 0; a < 3; ++a)
      for (size_t i = 0; i < kept[a].size(); ++i) s.voxels.planes[a][i] = ref_.planes[a][kept[a][i]];
    const Eigen::Vector3i d = s.voxels.dims;
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const long long in = block(kept, i, j, k), volume = block_volume(kept, i, j, k);
          s.voxels.set(i, j, k, 2 * in >= volume && in > 0);
        }
    repair_topology(s.voxels, untwist_);
    if (s.voxels.count() == 0 || quad_genus(voxel_boundary(s.voxels).Q) != genus_) return std::nullopt;
    for (int k = 0; k < d.z(); ++k)
      for (int j = 0; j < d.y(); ++j)
        for (int i = 0; i < d.x(); ++i) {
          const long long in = block(kept, i, j, k);
          s.mismatch += s.voxels.at(i, j, k) ? block_volume(kept, i, j, k) - in : in;
        }
    s.domain = polycube_domain(s.voxels);
    if (s.domain.genus != genus_) return std::nullopt;
    return s;
  }

  // Greedy: remove the plane that costs the least mismatch per corner removed, until the budget.
  State simplify(State current, int budget, int* removed) {
    *removed = 0;
    while (current.domain.V.rows() > budget) {
      std::optional<State> best;
      std::array<std::vector<int>, 3> best_kept;
      double best_score = std::numeric_limits<double>::infinity();
      for (int a = 0; a < 3; ++a)
        // Keep the two outermost planes on each side: the outer layer of cells stays empty.
        for (size_t p = 2; p + 2 < kept_[a].size(); ++p) {
          auto kept = kept_;
          kept[a].erase(kept[a].begin() + static_cast<long>(p));
          auto s = evaluate(kept);
          if (!s) continue;
          const long long fewer = current.domain.V.rows() - s->domain.V.rows();
          const double cost = static_cast<double>(s->mismatch - current.mismatch);
          // Corners removed come first; among moves that remove none, the cheapest.
          const double score = fewer > 0 ? cost / fewer : 1e12 + cost;
          if (score < best_score) {
            best_score = score;
            best = std::move(s);
            best_kept = kept;
          }
        }
      if (!best) break;
      kept_ = best_kept;
      current = std::move(*best);
      ++*removed;
    }
    return current;
  }

  const std::array<std::vector<int>, 3>& kept() const { return kept_; }

 private:
  long long& P(int i, int j, int k) {
    return prefix_[static_cast<size_t>(i + (ref_.dims.x() + 1) * (j + (ref_.dims.y() + 1) * static_cast<long long>(k)))];
  }
  long long Pc(int i, int j, int k) const {
    return prefix_[static_cast<size_t>(i + (ref_.dims.x() + 1) * (j + (ref_.dims.y() + 1) * static_cast<long long>(k)))];
  }
  long long block(const std::array<std::vector<int>, 3>& kept, int i, int j, int k) const {
    const int x0 = kept[0][i], x1 = kept[0][i + 1], y0 = kept[1][j], y1 = kept[1][j + 1], z0 = kept[2][k],
              z1 = kept[2][k + 1];
    return Pc(x1, y1, z1) - Pc(x0, y1, z1) - Pc(x1, y0, z1) - Pc(x1, y1, z0) + Pc(x0, y0, z1) + Pc(x0, y1, z0) +
           Pc(x1, y0, z0) - Pc(x0, y0, z0);
  }
  static long long block_volume(const std::array<std::vector<int>, 3>& kept, int i, int j, int k) {
    return static_cast<long long>(kept[0][i + 1] - kept[0][i]) * (kept[1][j + 1] - kept[1][j]) * (kept[2][k + 1] - kept[2][k]);
  }

  const VoxelSet& ref_;
  int genus_;
  bool untwist_;
  std::vector<long long> prefix_;
  std::array<std::vector<int>, 3> kept_;
};

// Cells of `fine` whose occupancy differs from that of the cell of `coarse` containing their centre
// (coarse: fine with some lattice planes removed).
long long mismatch(const VoxelSet& fine, const VoxelSet& coarse) {
  std::array<std::vector<int>, 3> to_coarse;
  for (int a = 0; a < 3; ++a)
    for (int i = 0; i < fine.dims[a]; ++i) {
      const double centre = 0.5 * (fine.planes[a][i] + fine.planes[a][i + 1]);
      const auto& p = coarse.planes[a];
      to_coarse[a].push_back(std::clamp(static_cast<int>(std::upper_bound(p.begin(), p.end(), centre) - p.begin()) - 1, 0,
                                        coarse.dims[a] - 1));
    }
  long long m = 0;
  for (int k = 0; k < fine.dims.z(); ++k)
    for (int j = 0; j < fine.dims.y(); ++j)
      for (int i = 0; i < fine.dims.x(); ++i)
        m += fine.at(i, j, k) != coarse.at(to_coarse[0][i], to_coarse[1][j], to_coarse[2][k]);
  return m;
}

// The repaired voxel set at n cells along the longest side, if it has the genus as one 2-manifold.
std::optional<VoxelSet> topological_voxels(const LevelSet& distance, const Eigen::AlignedBox3d& box, int n, int genus,
                                           bool untwist, double dilation) {
  VoxelSet v = voxelize(distance, box, 1.0 / n, dilation);
  repair_topology(v, untwist);
  if (v.count() == 0 || quad_genus(voxel_boundary(v).Q) != genus) return std::nullopt;
  return v;
}

}  // namespace

SeedField seed_field(const TriMesh& surface, const PolycubeSeedOptions& opt) {
  const Frame frame = normalizing_frame(surface, opt.align);
  TriMesh local{frame.to_local(surface.V), surface.F};
  const Eigen::AlignedBox3d box(local.V.colwise().minCoeff().transpose(), local.V.colwise().maxCoeff().transpose());
  // One signed distance field, finer than every grid tried, sampled at each grid's cell centres.
  LevelSet distance = LevelSet::from_surface(local, 0.5 / opt.max_cells);
  return SeedField{frame, std::move(local), std::move(distance), box};
}

PolycubeSeed seed_polycube(const TriMesh& surface, int genus, const PolycubeSeedOptions& opt) {
  return seed_polycube(seed_field(surface, opt), genus, opt);
}

PolycubeSeed seed_polycube(const SeedField& field, int genus, const PolycubeSeedOptions& opt) {
  PolycubeSeed seed;
  seed.frame = field.frame;
  seed.dilation = opt.dilation;
  const LevelSet& distance = field.distance;
  const Eigen::AlignedBox3d& box = field.box;

  // The grid asked for; else the finest uniform grid that keeps the topology and fits the budget;
  // else the coarsest that keeps the topology, to simplify.
  std::optional<VoxelSet> fitting, coarsest;
  int fitting_n = 0, coarsest_n = 0, over = 0;
  if (opt.start_cells > 0) {
    for (int n = std::max(opt.start_cells, 2); n <= opt.max_cells && !fitting; ++n) {
      fitting = topological_voxels(distance, box, n, genus, opt.untwist, opt.dilation);
      fitting_n = n;
    }
    if (!fitting)
      throw MeshingError("polycube: no voxel grid from " + std::to_string(opt.start_cells) + " to " +
                         std::to_string(opt.max_cells) + " cells keeps genus " + std::to_string(genus) +
                         " as one closed 2-manifold");
  } else {
    for (int n = 2; n <= opt.max_cells && over < 3; ++n) {
      if (std::find(opt.excluded_cells.begin(), opt.excluded_cells.end(), n) != opt.excluded_cells.end()) continue;
      auto v = topological_voxels(distance, box, n, genus, opt.untwist, opt.dilation);
      if (!v) continue;
      const int corners = static_cast<int>(polycube_domain(*v).V.rows());
      if (!coarsest) {
        coarsest = v;
        coarsest_n = n;
        seed.corners_before = corners;
      }
      if (corners <= opt.corner_budget) {
        fitting = std::move(v);
        fitting_n = n;
        over = 0;
      } else if (fitting || !opt.simplify) {
        ++over;
      } else {
        break;  // the coarsest topological grid is over budget: simplify it
      }
    }
    if (!coarsest)
      throw MeshingError("polycube: no voxel grid up to " + std::to_string(opt.max_cells) +
                         " cells keeps genus " + std::to_string(genus) + " as one closed 2-manifold");
  }
  const VoxelSet& reference = fitting ? *fitting : *coarsest;
  seed.cells = fitting ? fitting_n : coarsest_n;
  seed.staircase_distance_power = opt.staircase_distance_power;
  PlaneSimplifier simplifier(reference, genus, opt.untwist);
  auto start = simplifier.evaluate(simplifier.kept());
  if (!start) throw MeshingError("polycube: internal error, the reference voxel set lost its genus");
  if (fitting) seed.corners_before = static_cast<int>(start->domain.V.rows());
  PlaneSimplifier::State result = std::move(*start);
  if (opt.simplify && result.domain.V.rows() > opt.corner_budget) {
    // Local moves first; lattice planes only if they cannot meet the budget.
    StaircaseOptions local_opt;
    local_opt.corner_budget = opt.corner_budget;
    local_opt.untwist = opt.untwist;
    local_opt.distance_power = opt.staircase_distance_power;
    StaircaseResult r = simplify_staircases(result.voxels, reference, genus, local_opt);
    seed.staircase_moves = r.moves;
    result.domain = std::move(r.domain);
    result.mismatch = r.mismatch;
  }
  if (opt.simplify && result.domain.V.rows() > opt.corner_budget) {
    PlaneSimplifier planes(result.voxels, genus, opt.untwist);
    auto s = planes.evaluate(planes.kept());
    if (!s) throw MeshingError("polycube: internal error, the simplified voxel set lost its genus");
    result = planes.simplify(std::move(*s), opt.corner_budget, &seed.planes_removed);
    result.mismatch = mismatch(reference, result.voxels);
  }
  if (result.domain.V.rows() > opt.corner_budget && !opt.exceed_budget)
    throw MeshingError("polycube: no polycube of genus " + std::to_string(genus) + " within " +
                       std::to_string(opt.corner_budget) + " corners was found; the smallest has " +
                       std::to_string(result.domain.V.rows()) + " corners (use --corners " +
                       std::to_string(result.domain.V.rows()) + ")");
  seed.volume_error = static_cast<double>(result.mismatch) / std::max<long long>(1, reference.count());
  seed.voxels = std::move(result.voxels);
  seed.domain = std::move(result.domain);
  return seed;
}

}  // namespace polyhex
