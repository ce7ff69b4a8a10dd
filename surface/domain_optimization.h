#pragma once
// Polycube domain optimization (thesis chapter 3.4.1): re-scale the polycube within its
// topological class, corners fixed on the surface, to lower the map's distortion energy.
#include <array>
#include <vector>

#include "surface/map_energy.h"
#include "surface/polycube_domain.h"
#include "surface/projected_gradient.h"

namespace polyhex {

/// Equation 3.12 with the area penalty of 3.14, as a function of the segment lengths beta between
/// the sorted corner coordinates of each axis (the chain constraints of 3.13 eliminated: the
/// coordinates are the partial sums of the lengths, so facets spanning the same segment share it
/// and no corner appears). A facet of width w and height h whose map had the energies H1, H2 and A
/// at (w0, h0) contributes (w / w0)^2 H1 + (h / h0)^2 H2 + alpha (w h / (w0 h0))^2 A, which is exact:
/// the harmonic map onto the re-scaled rectangle is the re-scaled harmonic map.
class DomainEnergy {
 public:
  /// @param energy   map_energy of the current map on `domain`
  /// @param penalty  lambda of the area penalty, relative: lambda = penalty E(beta0) / Area0^2
  DomainEnergy(const PolycubeDomain& domain, const MapEnergy& energy, double alpha, double penalty);

  /// E(beta) + lambda (sum_k w_k h_k - Area0)^2; the gradient into `grad` when it is not null.
  double value(const Eigen::VectorXd& beta, Eigen::VectorXd* grad) const;
  /// The energy without the penalty.
  double distortion(const Eigen::VectorXd& beta) const;
  double total_area(const Eigen::VectorXd& beta) const;
  const Eigen::VectorXd& initial() const { return beta0_; }
  /// Corner positions for the lengths beta, the first coordinate of every axis kept.
  Eigen::MatrixX3d corners(const Eigen::VectorXd& beta) const;

 private:
  struct Facet {
    int axis[2], lo[2], hi[2];  // the two in-plane axes and the spanned coordinate indices
    double c[2], c_area;        // H / w0^2, H / h0^2, A / (w0 h0)^2
  };
  double side(const Eigen::VectorXd& beta, int axis, int lo, int hi) const;

  std::array<std::vector<double>, 3> coordinates_;  // sorted distinct corner coordinates per axis
  std::array<int, 3> offset_{};                     // first variable of each axis
  Eigen::MatrixX3i index_;                          // #C index of each corner coordinate
  std::vector<Facet> facets_;
  Eigen::VectorXd beta0_;
  double alpha_, area0_ = 0, lambda_ = 0;
};

struct DomainOptimizationOptions {
  double alpha = 1.0;                 ///< weight of the area term (--alpha)
  double min_segment_fraction = 0.5;  ///< each segment keeps at least this fraction of its length
  double penalty = 100;               ///< relative weight of the total-area penalty
  ProjectedGradientOptions solver;
};

struct DomainOptimization {
  Eigen::MatrixX3d V;               ///< the re-scaled corners, total area exactly the initial one
  double energy_before = 0, energy_after = 0;  ///< equation 3.12 at the initial and the final scaling
  int variables = 0, iterations = 0, evaluations = 0;
  double max_change = 0;            ///< largest relative change of a segment length
  double seconds = 0;
};

/// Minimizes DomainEnergy by projected Barzilai-Borwein gradient, lengths bounded below by
/// min_segment_fraction of their initial values, then scales the result to the initial total area
/// (the penalty only nearly keeps it) about the domain's bounding-box centre.
DomainOptimization optimize_domain(const PolycubeDomain& domain, const MapEnergy& energy,
                                   const DomainOptimizationOptions& opt = {});

}  // namespace polyhex
