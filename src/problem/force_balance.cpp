#include "oobleck/problem/force_balance.hpp"

#include <algorithm>

#include "oobleck/hydrodynamics/stokes_drag.hpp"
#include "oobleck/linalg/pcg.hpp"

namespace oobleck {

ForceBalance::ForceBalance(const ModelParameters& model, std::vector<double> radii, const Box& box,
                           SolverBackend backend)
    : model_(model),
      radii_(std::move(radii)),
      box_(box),
      solver_(make_sparse_solver(backend, true)),
      history_size_(static_cast<std::size_t>(oobleck::history_size(model.law))) {
  const std::size_t n = radii_.size();
  strain_forcing_ = Eigen::VectorXd::Zero(6 * n);
  conservative_ = Eigen::VectorXd::Zero(6 * n);
}

void ForceBalance::set_pairs(const PairList& pairs) {
  pairs_ = pairs;
  std::vector<std::pair<int, int>> p;
  p.reserve(pairs.size());
  for (const auto& s : pairs.slots()) p.emplace_back(s.i, s.j);
  matrix_ = BlockSparseMatrix(radii_.size(), p);
  pair_blocks_.resize(pairs.size());
  for (std::size_t s = 0; s < pairs.size(); ++s)
    pair_blocks_[s] = {matrix_.block_handle(pairs[s].i, pairs[s].j), matrix_.block_handle(pairs[s].j, pairs[s].i)};
  terms_.assign(pairs.size(), PairTerms{});
  has_factor_ = factor_fresh_ = false;  // a new pattern: the old factor does not apply
  stretch_.assign(pairs.size(), Vec3::Zero());
  history_.assign(history_size_ * pairs.size(), 0.0);
  ScopedTimer t(costs_.factorization);
  solver_->analyze(matrix_);
}

Vec3 ForceBalance::separation(std::size_t s, const double* x, double strain) const {
  const PairSlot& slot = pairs_[s];
  const Eigen::Map<const Vec3> xi(x + 3 * slot.i), xj(x + 3 * slot.j);
  return xj - xi + box_.image_offset(slot.image, strain);
}

void ForceBalance::assemble(const double* x, double strain, const double* histories, const ContactMode* modes) {
  ScopedTimer t(costs_.assembly);
  matrix_.set_zero();
  strain_forcing_.setZero();
  conservative_.setZero();
  const std::size_t n = radii_.size();
  // One-body Stokes drag; without it (stokes_drag = false) R can be singular for isolated particles.
  if (model_.stokes_drag)
    for (std::size_t p = 0; p < n; ++p)
      for (int k = 0; k < 3; ++k) {
        matrix_.add_diagonal(static_cast<int>(p), k, translational_drag(radii_[p]));
        matrix_.add_diagonal(static_cast<int>(p), 3 + k, rotational_drag(radii_[p]));
      }
  std::visit([&](const auto& law) { assemble_pairs(law, x, strain, histories, modes); }, model_.law);
}

template <class Law>
void ForceBalance::assemble_pairs(const Law& law, const double* x, double strain, const double* histories,
                                  const ContactMode* modes) {
  constexpr int H = Law::history_size;
  using History = HistoryT<double, H>;
  history_size_ = H;
  history_.resize(H * pairs_.size());
  const Mat3 e = imposed_rate_of_strain<double>(1.0);
  Mat6T<double> ii, ij, jj;
  for (std::size_t s = 0; s < pairs_.size(); ++s) {
    const PairSlot& slot = pairs_[s];
    const Vec3 r = separation(s, x, strain);
    const History h = histories ? History(Eigen::Map<const History>(histories + H * s)) : History::Zero();
    Eigen::Map<History>(history_.data() + H * s) = h;
    stretch_[s] = h.template head<3>();
    const ContactMode mode = modes ? modes[s] : ContactMode::automatic;
    PairTerms& term = terms_[s];
    term = evaluate_pair<double>(r, h, radii_[slot.i], radii_[slot.j], model_, law, mode);
    if (!term.interacting) continue;
    if (term.resistance.active) {
      term.resistance.blocks(ii, ij, jj);
      matrix_.add_block(matrix_.diagonal_handle(slot.i), ii);
      matrix_.add_block(matrix_.diagonal_handle(slot.j), jj);
      matrix_.add_block(pair_blocks_[s][0], ij);
      matrix_.add_block_transposed(pair_blocks_[s][1], ij);
      const Vec12T<double> fe = term.resistance.strain_forcing(e, r);
      strain_forcing_.segment<6>(6 * slot.i) += fe.head<6>();
      strain_forcing_.segment<6>(6 * slot.j) += fe.tail<6>();
    }
    const Vec12T<double> fc = term.conservative_force();
    conservative_.segment<6>(6 * slot.i) += fc.head<6>();
    conservative_.segment<6>(6 * slot.j) += fc.tail<6>();
  }
}

void ForceBalance::factorize() {
  ScopedTimer t(costs_.factorization);
  solver_->factor(matrix_);
  ++costs_.factorizations;
  has_factor_ = factor_fresh_ = true;
  refactor_next_ = false;
}

void ForceBalance::set_iterative(double tolerance, int refactor_after_iterations) {
  pcg_tolerance_ = tolerance;
  refactor_after_ = refactor_after_iterations;
}

void ForceBalance::prepare(std::size_t signature) {
  // Contacts switch the squeeze resistance (lubrication ↔ dashpot) by orders of
  // magnitude: a factor from another contact set is a poor preconditioner.
  if (pcg_tolerance_ <= 0 || !has_factor_ || refactor_next_ || signature != factor_signature_) {
    factorize();
    factor_signature_ = signature;
  } else {
    factor_fresh_ = false;
  }
}

void ForceBalance::solve(const Eigen::VectorXd& b, Eigen::VectorXd& u) {
  ScopedTimer t(costs_.solves);
  u.resize(b.size());
  ++costs_.solve_calls;
  if (factor_fresh_) {
    solver_->solve(b.data(), u.data());
    return;
  }
  // Warm start from the preconditioner's own answer.
  solver_->solve(b.data(), u.data());
  const PcgResult r = preconditioned_cg([this](const Eigen::VectorXd& x, Eigen::VectorXd& y) { matrix_.multiply(x, y); },
                                        [this](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
                                          y.resize(x.size());
                                          solver_->solve(x.data(), y.data());
                                        },
                                        b, u, pcg_tolerance_, 4 * refactor_after_);
  costs_.iterative_iterations += r.iterations;
  if (!r.converged || r.iterations > refactor_after_) {
    refactor_next_ = true;
    if (!r.converged) {  // fall back to a direct solve now
      factorize();
      solver_->solve(b.data(), u.data());
    }
  }
}

void ForceBalance::velocities(double shear_rate, Eigen::VectorXd& u) {
  const Eigen::VectorXd b = shear_rate * strain_forcing_ + conservative_;
  solve(b, u);
}

Vec12T<double> ForceBalance::pair_velocity(std::size_t s, const Eigen::VectorXd& u) const {
  Vec12T<double> v;
  v << u.segment<6>(6 * pairs_[s].i), u.segment<6>(6 * pairs_[s].j);
  return v;
}

StressComponents ForceBalance::stress(const Eigen::VectorXd& u, double shear_rate) const {
  StressComponents sc;
  const Mat3 e = imposed_rate_of_strain<double>(shear_rate);
  for (double a : radii_) sc.einstein += einstein_stresslet(a, e);
  for (std::size_t s = 0; s < pairs_.size(); ++s) {
    const PairTerms& t = terms_[s];
    if (!t.interacting) continue;
    const Vec3& r = t.geometry.r;
    auto dipole = [&](const Vec3& f) -> Mat3 { return 0.5 * (r * f.transpose() + f * r.transpose()); };
    if (t.resistance.active) {
      const Vec12T<double> v = pair_velocity(s, u);
      const Mat3 lub = t.resistance.stresslet(v, e);
      if (t.touching) {
        sc.dashpot += lub + dipole(t.resistance.dashpot_force(v, e, r));
      } else {
        sc.hydro += lub;
      }
    }
    if (t.touching) sc.contact += dipole(t.contact.force_i);
    sc.repulsion += dipole(-t.repulsion * t.geometry.normal);
  }
  sc = sc.scaled(1.0 / box_.volume());
  sc.solvent = 2.0 * solvent_viscosity * e;  // intensive: not a sum over particles
  return sc;
}

ContactCounts ForceBalance::contact_counts() const {
  ContactCounts c;
  bool first = true;
  for (const auto& t : terms_) {
    if (!t.interacting) continue;
    const double scaled_gap = t.geometry.gap / t.geometry.mean_radius();
    c.min_gap = first ? scaled_gap : std::min(c.min_gap, scaled_gap);
    first = false;
    if (!t.touching) continue;
    ++c.contacts;
    if (t.contact.tangential_force.squaredNorm() > 0) ++c.frictional;
    if (t.contact.sliding) ++c.sliding;
    c.max_overlap = std::max(c.max_overlap, -scaled_gap);
  }
  return c;
}

}  // namespace oobleck
