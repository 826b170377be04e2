#include "oobleck/problem/newton_system.hpp"

#include <Eigen/Dense>

#include "oobleck/linalg/gmres.hpp"

namespace oobleck {

namespace {
// (I − γ e_x e_zᵀ)⁻¹: the affine flow makes dx/dγ depend on z.
Eigen::Matrix3d position_lambda_inverse(double gamma) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(0, 2) = gamma;
  return m;
}
}  // namespace

void NewtonSystem::set_pattern(const BlockSparseMatrix& r) {
  matrix_ = r;
  handles_.clear();  // handles into the old pattern: a new list of the same length has other blocks
  ScopedTimer t(costs_.factorization);
  if (method_ == NewtonMethod::gmres_symmetric) {
    symmetric_ = r;
    solver_ = make_sparse_solver(SolverBackend::cholmod, true);
    solver_->analyze(symmetric_);
  } else {
    solver_ = make_sparse_solver(backend_, false);
    solver_->analyze(matrix_);
  }
  fallback_.reset();
  use_fallback_ = false;
  valid_ = false;
  refactor_next_ = true;  // no factor of this pattern yet
  factor_fresh_ = false;
}

void NewtonSystem::set_iterative(double tolerance, int refactor_after) {
  gmres_tolerance_ = tolerance;
  refactor_after_ = refactor_after;
}

void NewtonSystem::factor_fallback() {
  ScopedTimer t(costs_.factorization);
  if (!fallback_) {
    fallback_ = make_sparse_solver(SolverBackend::umfpack, false);
    fallback_->analyze(matrix_);
  }
  fallback_->factor(matrix_);
  ++costs_.factorizations;
  use_fallback_ = true;
}

void NewtonSystem::factor_preconditioner() {
  use_fallback_ = false;
  ScopedTimer t(costs_.factorization);
  if (method_ == NewtonMethod::gmres_symmetric) {
    // sym(N) = (N + Nᵀ)/2 on the (symmetric) pattern: average each entry with its mirror.
    const auto& mirror = matrix_.transpose_index();
    const auto& v = matrix_.values();
    auto& sv = symmetric_.values();
    for (std::size_t k = 0; k < v.size(); ++k) sv[k] = 0.5 * (v[k] + v[mirror[k]]);
    try {
      solver_->factor(symmetric_);
    } catch (const std::runtime_error&) {
      refactor_next_ = true;  // sym(N) is not positive definite here: factor N itself
      factor_fallback();
      return;
    }
  } else {
    solver_->factor(matrix_);
  }
  ++costs_.factorizations;
  refactor_next_ = false;
}

void NewtonSystem::solve_matrix(const Eigen::VectorXd& f, double* w) {
  if (use_fallback_) {
    fallback_->solve(f.data(), w);
    return;
  }
  if (factor_fresh_ && method_ == NewtonMethod::direct) {
    solver_->solve(f.data(), w);
    return;
  }
  // The stale factor preconditions GMRES; its own answer is the initial guess.
  Eigen::Map<Eigen::VectorXd> x(w, f.size());
  Eigen::VectorXd guess(f.size());
  solver_->solve(f.data(), guess.data());
  Eigen::VectorXd xx = guess;
  const GmresResult r = gmres([this](const Eigen::VectorXd& u, Eigen::VectorXd& v) { matrix_.multiply(u, v); },
                              [this](const Eigen::VectorXd& u, Eigen::VectorXd& v) {
                                v.resize(u.size());
                                solver_->solve(u.data(), v.data());
                              },
                              f, xx, gmres_tolerance_, 4 * refactor_after_, 4 * refactor_after_);
  costs_.iterative_iterations += r.iterations;
  if (!r.converged || r.iterations > refactor_after_) refactor_next_ = true;
  if (!r.converged) {
    if (method_ == NewtonMethod::direct) {  // fall back to a fresh factorization now
      factor_preconditioner();
      factor_fresh_ = true;
      solver_->solve(f.data(), w);
      return;
    }
    // GMRES stalled on sym(N): solve this setup exactly with a factorization of N.
    factor_fallback();
    fallback_->solve(f.data(), w);
    return;
  }
  x = xx;
}

void NewtonSystem::setup(const SystemLinearization& lin, double gamma, std::size_t signature) {
  lin_ = lin;
  resistance_values_ = lin.resistance->values();
  signature_ = signature;
  reassemble(gamma);
}

void NewtonSystem::reassemble(double gamma) {
  const SystemLinearization& lin = lin_;
  gamma_ = gamma;
  const PairList& pairs = *lin.pairs;
  {
    ScopedTimer t(costs_.assembly);
    if (handles_.size() != pairs.size()) {
      handles_.resize(pairs.size());
      for (std::size_t s = 0; s < pairs.size(); ++s) {
        const int i = pairs[s].i, j = pairs[s].j;
        handles_[s] = {matrix_.block_handle(i, i), matrix_.block_handle(i, j), matrix_.block_handle(j, i),
                       matrix_.block_handle(j, j)};
      }
    }
    matrix_.values() = resistance_values_;
    visit_history_size(lin.history_size, [&](auto h) { add_slot_blocks<decltype(h)::value>(gamma); });
  }
  valid_ = true;
  const bool reuse = (gmres_tolerance_ > 0 || method_ == NewtonMethod::gmres_symmetric) && !refactor_next_;
  factor_fresh_ = false;
  use_fallback_ = false;
  if (reuse) return;  // keep the old factor as GMRES's preconditioner
  factor_preconditioner();
  factor_fresh_ = true;
}

template <int H>
void NewtonSystem::add_slot_blocks(double gamma) {
  using MatH = Eigen::Matrix<double, H, H>;
  const SystemLinearization& lin = lin_;
  const std::size_t slots = lin.pairs->size();
  const double c = lin.rate_scale;
  const Eigen::Matrix3d lx = position_lambda_inverse(gamma * lin.affine_rate);
  history_lambda_inverse_.resize(slots);
  Eigen::Matrix<double, 12, 12> local;
  BlockSparseMatrix::Block block;
  for (std::size_t s = 0; s < slots; ++s) {
    if (!lin.active[s]) {
      history_lambda_inverse_[s] = MatH::Identity() / (1.0 + gamma * c * lin.stretch_decay);
      continue;
    }
    const PairLinearization& p = (*lin.slots)[s];
    const MatH rate_history = p.rate_history;
    const Eigen::Matrix<double, H, 3> rate_r = p.rate_r;
    const Eigen::Matrix<double, H, 12> rate_u = p.rate_u;
    const Eigen::Matrix<double, 12, H> force_history = p.force_history;
    const MatH lxi = (MatH::Identity() - gamma * c * rate_history).inverse();
    history_lambda_inverse_[s] = lxi;
    // History rows of Λ⁻¹Q over (u_i, u_j); positions enter through the rate's r-dependence.
    Eigen::Matrix<double, H, 12> g = c * (lxi * rate_u);
    const Eigen::Matrix<double, H, 3> through_positions = gamma * c * c * (lxi * rate_r * lx);
    g.template block<H, 3>(0, 0) -= through_positions;
    g.template block<H, 3>(0, 6) += through_positions;
    local.noalias() = -gamma * (force_history * g);
    const Eigen::Matrix<double, 12, 3> kr = gamma * c * (p.force_r * lx);
    local.block<12, 3>(0, 0) += kr;  // −γ K_r (−1) c Lx⁻¹
    local.block<12, 3>(0, 6) -= kr;
    block = local.block<6, 6>(0, 0);
    matrix_.add_block(handles_[s][0], block);
    block = local.block<6, 6>(0, 6);
    matrix_.add_block(handles_[s][1], block);
    block = local.block<6, 6>(6, 0);
    matrix_.add_block(handles_[s][2], block);
    block = local.block<6, 6>(6, 6);
    matrix_.add_block(handles_[s][3], block);
  }
}

void NewtonSystem::apply_lambda_inverse(const double* b, double* v) const {
  const StateLayout& layout = *lin_.layout;
  const Eigen::Matrix3d lx = position_lambda_inverse(gamma_ * lin_.affine_rate);
  for (std::size_t p = 0; p < layout.particles(); ++p) {
    const std::size_t o = layout.displacement(p);
    Eigen::Map<Eigen::Vector3d>(v + o) = lx * Eigen::Map<const Eigen::Vector3d>(b + o);
  }
  visit_history_size(lin_.history_size, [&](auto h) { apply_history_lambda_inverse<decltype(h)::value>(b, v); });
  if (layout.has_strain()) v[layout.strain()] = b[layout.strain()];  // γ̇ frozen (∂γ̇/∂y: suspension_stress_newton.cpp)
}

template <int H>
void NewtonSystem::apply_history_lambda_inverse(const double* b, double* v) const {
  using VecH = Eigen::Matrix<double, H, 1>;
  const StateLayout& layout = *lin_.layout;
  const PairList& pairs = *lin_.pairs;
  const double c = lin_.rate_scale;
  for (std::size_t s = 0; s < layout.slots(); ++s) {
    const std::size_t o = layout.history(s);
    VecH rhs = Eigen::Map<const VecH>(b + o);
    if (lin_.active[s]) {
      const Eigen::Map<const Eigen::Vector3d> vi(v + layout.displacement(pairs[s].i)), vj(v + layout.displacement(pairs[s].j));
      const Eigen::Matrix<double, H, 3> rate_r = (*lin_.slots)[s].rate_r;
      rhs += gamma_ * c * (rate_r * (vj - vi));
    }
    const Eigen::Matrix<double, H, H> lxi = history_lambda_inverse_[s];
    Eigen::Map<VecH>(v + o) = lxi * rhs;
  }
}

void NewtonSystem::apply_k(const double* v, Eigen::VectorXd& f) const {
  f.setZero(6 * lin_.layout->particles());
  visit_history_size(lin_.history_size, [&](auto h) { apply_k_slots<decltype(h)::value>(v, f); });
}

template <int H>
void NewtonSystem::apply_k_slots(const double* v, Eigen::VectorXd& f) const {
  const StateLayout& layout = *lin_.layout;
  const PairList& pairs = *lin_.pairs;
  for (std::size_t s = 0; s < layout.slots(); ++s) {
    if (!lin_.active[s]) continue;
    const int i = pairs[s].i, j = pairs[s].j;
    const PairLinearization& p = (*lin_.slots)[s];
    const Eigen::Map<const Eigen::Vector3d> vi(v + layout.displacement(i)), vj(v + layout.displacement(j));
    const Eigen::Map<const Eigen::Matrix<double, H, 1>> vs(v + layout.history(s));
    const Eigen::Matrix<double, 12, H> force_history = p.force_history;
    const Eigen::Matrix<double, 12, 1> df = p.force_r * (vj - vi) + force_history * vs;
    f.segment<6>(6 * i) += df.head<6>();
    f.segment<6>(6 * j) += df.tail<6>();
  }
}

void NewtonSystem::add_gamma_q(const Eigen::VectorXd& w, double* b) const {
  const StateLayout& layout = *lin_.layout;
  const double gc = gamma_ * lin_.rate_scale;
  for (std::size_t p = 0; p < layout.particles(); ++p)
    Eigen::Map<Eigen::Vector3d>(b + layout.displacement(p)) += gc * w.segment<3>(6 * p);
  visit_history_size(lin_.history_size, [&](auto h) { add_gamma_q_slots<decltype(h)::value>(w, b); });
}

template <int H>
void NewtonSystem::add_gamma_q_slots(const Eigen::VectorXd& w, double* b) const {
  const StateLayout& layout = *lin_.layout;
  const PairList& pairs = *lin_.pairs;
  const double gc = gamma_ * lin_.rate_scale;
  for (std::size_t s = 0; s < layout.slots(); ++s) {
    if (!lin_.active[s]) continue;
    Eigen::Matrix<double, 12, 1> ws;
    ws << w.segment<6>(6 * pairs[s].i), w.segment<6>(6 * pairs[s].j);
    const Eigen::Matrix<double, H, 12> rate_u = (*lin_.slots)[s].rate_u;
    Eigen::Map<Eigen::Matrix<double, H, 1>>(b + layout.history(s)) += gc * (rate_u * ws);
  }
}

void NewtonSystem::solve(const double* b, double* z) {
  ScopedTimer t(costs_.solves);
  const std::size_t n = lin_.layout->size();
  std::vector<double> v(n), bb(b, b + n);
  apply_lambda_inverse(b, v.data());
  Eigen::VectorXd f, w(6 * lin_.layout->particles());
  apply_k(v.data(), f);
  solve_matrix(f, w.data());
  ++costs_.solve_calls;
  add_gamma_q(w, bb.data());
  apply_lambda_inverse(bb.data(), z);
}

void NewtonSystem::solve_dae(const double* b_y, const double* b_u, double* dy, double* du) {
  ScopedTimer t(costs_.solves);
  const std::size_t n = lin_.layout->size(), m = 6 * lin_.layout->particles();
  std::vector<double> v(n), bb(b_y, b_y + n);
  apply_lambda_inverse(b_y, v.data());
  Eigen::VectorXd f;
  apply_k(v.data(), f);
  f = gamma_ * f + Eigen::Map<const Eigen::VectorXd>(b_u, static_cast<Eigen::Index>(m));
  Eigen::Map<Eigen::VectorXd> w(du, static_cast<Eigen::Index>(m));
  solve_matrix(f, du);
  ++costs_.solve_calls;
  // δy = γ Λ⁻¹ (b_y + Q δu): add_gamma_q adds γQ, so scale b_y by γ first.
  for (double& x : bb) x *= gamma_;
  add_gamma_q(w, bb.data());
  apply_lambda_inverse(bb.data(), dy);
}

}  // namespace oobleck
