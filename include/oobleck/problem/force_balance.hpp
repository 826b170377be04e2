// The force balance at one configuration: assembles the sparse resistance matrix R
// (Stokes drag + pair lubrication or dashpot), the strain forcing and the contact and
// repulsive forces, solves R (U − U∞) = γ̇ F_E + F_C, and sums the stress.
// Not time integration: integrators reach this through problem/suspension.hpp.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "oobleck/forces/pair_interaction.hpp"
#include "oobleck/geometry/pair_list.hpp"
#include "oobleck/geometry/simple_shear.hpp"
#include "oobleck/linalg/block_sparse.hpp"
#include "oobleck/linalg/sparse_solver.hpp"
#include "oobleck/stress/stress.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

struct ContactCounts {
  int contacts = 0, frictional = 0, sliding = 0;
  double max_overlap = 0;  // largest −h/ā over touching pairs (0 if none)
  double min_gap = 0;      // smallest h/ā over interacting pairs (can be negative)
};

class ForceBalance {
 public:
  ForceBalance(const ModelParameters& model, std::vector<double> radii, const Box& box, SolverBackend backend);

  const ModelParameters& model() const { return model_; }
  ModelParameters& model() { return model_; }
  std::size_t particle_count() const { return radii_.size(); }
  const std::vector<double>& radii() const { return radii_; }
  const Box& box() const { return box_; }

  // New pair list: new matrix pattern and symbolic analysis.
  void set_pairs(const PairList& pairs);
  const PairList& pairs() const { return pairs_; }

  // Pair separation of slot s for absolute (unwrapped) positions x (3n) at this strain.
  Vec3 separation(std::size_t s, const double* x, double strain) const;

  // Evaluate every pair at positions x (3n) and contact histories (H per slot, H of the
  // model's law; null: zero), fill R and the force vectors. `modes` (one per slot) may
  // be null: contact read off the geometry.
  void assemble(const double* x, double strain, const double* histories, const ContactMode* modes = nullptr);
  void factorize();
  // Reuse the last factorization as a preconditioner (PCG) unless the contact set
  // changed since it was made or the last solve needed too many iterations; otherwise
  // refactor. `signature` identifies the contact set of the current assembly.
  void prepare(std::size_t signature);
  // u = R⁻¹ b (6n): a direct solve with a fresh factor, or PCG on a stale one.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& u);
  // Iterative RHS solves: relative residual tolerance (0: always refactor and solve directly).
  void set_iterative(double tolerance, int refactor_after_iterations);
  bool factor_is_fresh() const { return factor_fresh_; }
  // Velocities relative to U∞ at shear rate γ̇ (relative to the reference rate).
  void velocities(double shear_rate, Eigen::VectorXd& u);

  const BlockSparseMatrix& resistance() const { return matrix_; }
  const Eigen::VectorXd& strain_forcing() const { return strain_forcing_; }  // unit rate, 6n
  const Eigen::VectorXd& conservative_force() const { return conservative_; }  // springs + repulsion
  const std::vector<PairTerms>& terms() const { return terms_; }
  const std::vector<Vec3>& stretches() const { return stretch_; }  // tangential stretches, as assembled
  const double* history(std::size_t s) const { return history_.data() + history_size_ * s; }  // as assembled
  std::size_t history_size() const { return history_size_; }

  // Pair velocity (U_i, Ω_i, U_j, Ω_j) relative to U∞.
  Vec12T<double> pair_velocity(std::size_t s, const Eigen::VectorXd& u) const;

  StressComponents stress(const Eigen::VectorXd& u, double shear_rate) const;
  ContactCounts contact_counts() const;

  CostBreakdown& costs() { return costs_; }
  const CostBreakdown& costs() const { return costs_; }
  SparseSolver& solver() { return *solver_; }

 private:
  ModelParameters model_;
  std::vector<double> radii_;
  Box box_;
  PairList pairs_;
  BlockSparseMatrix matrix_;
  std::unique_ptr<SparseSolver> solver_;
  std::vector<std::array<int, 2>> pair_blocks_;  // handles of (i, j) and (j, i)
  std::vector<PairTerms> terms_;
  std::vector<Vec3> stretch_;     // the first 3 history values of each slot
  std::vector<double> history_;   // H per slot
  std::size_t history_size_ = 3;
  template <class Law>
  void assemble_pairs(const Law& law, const double* x, double strain, const double* histories,
                      const ContactMode* modes);
  Eigen::VectorXd strain_forcing_, conservative_;
  CostBreakdown costs_;
  double pcg_tolerance_ = 0;
  int refactor_after_ = 25;
  bool has_factor_ = false, factor_fresh_ = false, refactor_next_ = false;
  std::size_t factor_signature_ = 0;
  std::vector<double> factor_values_;  // the matrix the factor was made from (for PCG restarts)
};

}  // namespace oobleck
