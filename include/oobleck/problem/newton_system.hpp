// The Newton matrix of the implicit integrators, solved exactly in velocity space:
// M = I − γJ with J = Q R⁻¹ K + D becomes (R − γ K Λ⁻¹ Q) w = K Λ⁻¹ b, z = Λ⁻¹(b + γQw),
// Λ = I − γD, a 6n × 6n sparse system with the pattern of R. Not the RHS.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "oobleck/geometry/pair_list.hpp"
#include "oobleck/linalg/block_sparse.hpp"
#include "oobleck/linalg/sparse_solver.hpp"
#include "oobleck/problem/pair_kinetics.hpp"
#include "oobleck/state/state_layout.hpp"
#include "oobleck/util/timer.hpp"

namespace oobleck {

// Linearization of the suspension's equations at one state, gathered per slot.
struct SystemLinearization {
  const StateLayout* layout = nullptr;
  const PairList* pairs = nullptr;
  const BlockSparseMatrix* resistance = nullptr;  // R at the state
  const std::vector<PairLinearization>* slots = nullptr;
  int history_size = 3;      // H of the contact law: the slots' Λ blocks are H × H
  std::vector<char> active;  // slot has forces or a velocity-dependent rate
  double rate_scale = 1;     // c: rates are c·(kinematic rate) (1: the independent variable is γ̇_ref t)
  double affine_rate = 1;    // ∂(imposed x velocity)/∂z: 1 per unit strain, γ̇/γ̇_ref per unit time
  double stretch_decay = 1e3;  // 1/t_n: the history decay of slots out of contact
};

// How the Newton matrix N is solved: a direct factorization of N (UMFPACK or KLU), or
// GMRES preconditioned by a CHOLMOD factor of its symmetric part (N is symmetric but for
// lubrication-gradient and sliding terms). Either factor may be reused across setups.
enum class NewtonMethod { direct, gmres_symmetric };

class NewtonSystem {
 public:
  explicit NewtonSystem(SolverBackend backend, NewtonMethod method = NewtonMethod::direct)
      : backend_(backend), method_(method) {}

  void set_pattern(const BlockSparseMatrix& r);
  // Build and factor R − γ K Λ⁻¹ Q. `signature` identifies the contact set it saw.
  void setup(const SystemLinearization& lin, double gamma, std::size_t signature);
  // The same linearization (and R values) as the last setup, at a new γ.
  void reassemble(double gamma);
  // M z = b (state space, CVODE form); the time row (if any) is the identity.
  void solve(const double* b, double* z);
  // [[αI − D, −Q], [−K, R]] (δy; δu) = (b_y; b_u), α = 1/γ (IDA, KINSOL).
  void solve_dae(const double* b_y, const double* b_u, double* dy, double* du);

  // Solve with GMRES preconditioned by the last factorization of an earlier Newton matrix
  // (relative tolerance), refactoring when a solve needs more than `refactor_after`
  // iterations; tolerance 0: factor at every setup and solve directly.
  void set_iterative(double tolerance, int refactor_after);

  std::size_t signature() const { return signature_; }
  double gamma() const { return gamma_; }
  const CostBreakdown& costs() const { return costs_; }
  CostBreakdown& costs() { return costs_; }
  const BlockSparseMatrix& matrix() const { return matrix_; }

 private:
  void apply_lambda_inverse(const double* b, double* v) const;  // v = Λ⁻¹ b (state space)
  void apply_k(const double* v, Eigen::VectorXd& f) const;      // f = K v (6n)
  void add_gamma_q(const Eigen::VectorXd& w, double* b) const;   // b += γ Q w
  void solve_matrix(const Eigen::VectorXd& f, double* w);          // w = N⁻¹ f

  void factor_preconditioner();
  // The per-slot kernels, instantiated for each law's history size H.
  template <int H>
  void add_slot_blocks(double gamma);
  template <int H>
  void apply_history_lambda_inverse(const double* b, double* v) const;
  template <int H>
  void apply_k_slots(const double* v, Eigen::VectorXd& f) const;
  template <int H>
  void add_gamma_q_slots(const Eigen::VectorXd& w, double* b) const;

  SolverBackend backend_;
  NewtonMethod method_;
  std::unique_ptr<SparseSolver> solver_;    // factors N (direct) or sym(N) (gmres_symmetric)
  std::unique_ptr<SparseSolver> fallback_;  // UMFPACK on N when sym(N) is indefinite or GMRES stalls
  bool use_fallback_ = false;               // the current setup solves with fallback_
  void factor_fallback();
  BlockSparseMatrix matrix_, symmetric_;
  std::vector<std::array<int, 4>> handles_;  // (ii, ij, ji, jj) per slot
  SystemLinearization lin_;
  std::vector<double> resistance_values_;  // R at the last linearization
  // (I − γ c ∂rate/∂ξ)⁻¹ per slot, H × H
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxContactHistory,
                            kMaxContactHistory>>
      history_lambda_inverse_;
  double gamma_ = 0;
  std::size_t signature_ = 0;
  CostBreakdown costs_;
  bool valid_ = false;
  double gmres_tolerance_ = 0;
  int refactor_after_ = 15;
  bool factor_fresh_ = false, refactor_next_ = true;
};

}  // namespace oobleck
