#include "solver/consistent/stokes_step.hpp"

#include <algorithm>
#include <cmath>

#include "linear/kernels.hpp"

namespace mpsoil {

namespace {

using Mat3 = std::array<double, 9>;

inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Inverse of a symmetric 3x3 block restricted to its free components (the
// fixed ones become identity rows), for the block-Jacobi preconditioner.
Mat3 invert_free(Mat3 m, std::uint8_t fixed) {
  for (int c = 0; c < 3; ++c)
    if (fixed >> c & 1) {
      for (int k = 0; k < 3; ++k) m[3 * c + k] = m[3 * k + c] = 0.0;
      m[4 * c] = 1.0;
    }
  const double c00 = m[4] * m[8] - m[5] * m[7], c01 = m[5] * m[6] - m[3] * m[8],
               c02 = m[3] * m[7] - m[4] * m[6];
  const double det = m[0] * c00 + m[1] * c01 + m[2] * c02;
  Mat3 inv{};
  if (!(std::abs(det) > 0.0)) {
    for (int c = 0; c < 3; ++c) inv[4 * c] = m[4 * c] > 0 ? 1.0 / m[4 * c] : 0.0;
  } else {
    inv = {c00 / det, (m[2] * m[7] - m[1] * m[8]) / det, (m[1] * m[5] - m[2] * m[4]) / det,
           c01 / det, (m[0] * m[8] - m[2] * m[6]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
           c02 / det, (m[1] * m[6] - m[0] * m[7]) / det, (m[0] * m[4] - m[1] * m[3]) / det};
  }
  for (int c = 0; c < 3; ++c)
    if (fixed >> c & 1)
      for (int k = 0; k < 3; ++k) inv[3 * c + k] = inv[3 * k + c] = 0.0;
  return inv;
}

template <class F>
void parallel_for(std::size_t n, F&& f) {
  const auto sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > 2048)
  for (std::ptrdiff_t i = 0; i < sn; ++i) f(static_cast<std::size_t>(i));
}

// In chunks fixed by the length, not by the thread count (linear/kernels.hpp):
// OpenMP's reduction(+) would make the CG, and so q_u, depend on the thread
// count in the last digits.
double masked_dot(std::span<const double> a, std::span<const double> b) {
  return linear::chunked_sum(a.size(), [&](std::size_t begin, std::size_t end) {
    double s = 0.0;
    for (std::size_t i = begin; i < end; ++i) s += a[i] * b[i];
    return s;
  });
}

}  // namespace

void StokesStep::set_coefficients(const ParticleProperties& props, const MpsConstants& c, double dt,
                                  const ConsistentSettings& s, const SolidTerms& solid) {
  const std::size_t rows = st_.rows();
  v_eta_.resize(rows);
  v_kappa_.resize(rows);
  stab_.resize(rows);
  v_rho_dt_.resize(rows);
  compressible_.assign(rows, 0);
  v_prestress_.clear();
  const double vol = c.volume;
  if (!solid.prestress.empty()) {
    v_prestress_.resize(rows);
    for (std::size_t r = 0; r < rows; ++r) {
      v_prestress_[r] = solid.prestress[st_.row_particle(r)];
      for (double& t : v_prestress_[r]) t *= vol;
    }
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = st_.row_particle(r);
    const double eta = props.viscosity[i], rho = props.density[i];
    // The penalty is scaled by the row's own stiffness — viscous, or
    // inertial where rho l0^2/dt dominates (water) — so the Uzawa update
    // contracts at the same rate in the rigid soil, the yielded soil and
    // water alike.
    const double stiffness = eta + rho * c.spacing * c.spacing / dt;
    v_eta_[r] = vol * eta;
    v_kappa_[r] = vol * s.penalty * stiffness;
    stab_[r] = st_.weighted_r2(r) > 0 ? 2.0 * vol * eta * s.stabilization / st_.weighted_r2(r) : 0.0;
    v_rho_dt_[r] = vol * rho / dt;
    if (!solid.bulk_stiffness.empty() && solid.bulk_stiffness[i] > 0.0) {
      compressible_[r] = 1;
      v_kappa_[r] = vol * solid.bulk_stiffness[i];
    }
  }
}

void StokesStep::raise_penalties_to_neighbourhood() {
  const std::size_t rows = st_.rows();
  const std::vector<double> own(v_kappa_.begin(), v_kappa_.end());
  parallel_for(rows, [&](std::size_t r) {
    if (compressible_[r] || given_rows_[r]) return;
    double stiffest = own[r];
    for (std::size_t k = st_.begin(r); k < st_.end(r); ++k) {
      const std::uint32_t rj = st_.row_of(st_.neighbor(k));
      if (rj != GradientStencil::kNoRow && !compressible_[rj]) stiffest = std::max(stiffest, own[rj]);
    }
    v_kappa_[r] = stiffest;
  });
}

void StokesStep::set_density_source(const MpsConstants& c, double dt, double relaxation,
                                    std::span<const std::uint8_t> surface,
                                    std::span<const std::uint8_t> solid) {
  const std::size_t rows = st_.rows();
  source_.assign(rows, 0.0);
  if (relaxation == 0.0 || surface.empty()) return;
  // div u = 0 keeps the volume of the continuum, not the packing of the
  // particles, which drifts (a 2-D dam break expanded by 36 %). The source
  // gamma (n - n0) / (n0 dt) returns it (the density term of the classic
  // scheme's source, in velocity form), weighted by the row's inertial
  // share so that a viscous soil keeps div u = 0.
  const double l2 = c.spacing * c.spacing;
  const auto full = static_cast<std::size_t>(0.75 * c.neighbours_nd);
  for (std::size_t r = 0; r < rows; ++r) {
    // Interior rows with a full neighbourhood only: at a free surface
    // n < n0 is the missing fluid, not expansion; and a fragment of spray
    // (a few particles pressed together) cannot move apart under a
    // constraint on its few rows, whose divergences sum to nothing (the
    // pressures of such a pair rose to 1e10 Pa).
    const std::size_t i = st_.row_particle(r);
    if (surface[i] || st_.end(r) - st_.begin(r) < full || (!solid.empty() && solid[i])) continue;
    double n = 0.0;
    for (std::size_t k = st_.begin(r); k < st_.end(r); ++k) n += st_.weight(k);
    const double inertia = v_rho_dt_[r] * l2;
    const double share = inertia / (v_eta_[r] + inertia);
    source_[r] = relaxation * share * (n - c.n0_nd) / (c.n0_nd * dt);
  }
}

bool StokesStep::needs_inertial_schur(const MpsConstants& c, const ParticleProperties& props,
                                      double dt) const {
  // The inertial inverse Schur complement of a smooth mode of depth H is
  // about share (H/l0)^2 eta, the penalty's 10 eta: at a share of 1e-5 it
  // is a tenth of the penalty even 300 l0 deep. The default UCT (share
  // 7e-8) builds none.
  for (std::size_t r = 0; r < st_.rows(); ++r) {
    const std::size_t i = st_.row_particle(r);
    if (inertia_matters(props.density[i], props.viscosity[i], c.spacing, dt)) return true;
  }
  return false;
}

void StokesStep::apply(std::span<const double> u, std::span<double> y, bool inertia) {
  const std::size_t rows = st_.rows();
  parallel_for(rows, [&](std::size_t r) {
    const std::size_t i = st_.row_particle(r);
    const double* ui = &u[3 * i];
    Mat3 L{};
    for (std::size_t k = st_.begin(r); k < st_.end(r); ++k) {
      const double* uj = &u[3 * st_.neighbor(k)];
      const auto& a = st_.a(k);
      const auto& m = pair_scale_[k];
      for (int p = 0; p < 3; ++p) {
        const double du = m[p] * (uj[p] - ui[p]);
        L[3 * p] += du * a[0];
        L[3 * p + 1] += du * a[1];
        L[3 * p + 2] += du * a[2];
      }
    }
    const double div = L[0] + L[4] + L[8];
    Mat3 q;
    for (int p = 0; p < 3; ++p)
      for (int b = 0; b < 3; ++b) q[3 * p + b] = v_eta_[r] * (L[3 * p + b] + L[3 * b + p]);
    for (int p = 0; p < 3; ++p) q[4 * p] += v_kappa_[r] * div;
    const double cs = stab_[r];
    for (std::size_t k = st_.begin(r); k < st_.end(r); ++k) {
      const double* uj = &u[3 * st_.neighbor(k)];
      const auto& x = st_.x(k);
      const auto& m = pair_scale_[k];
      std::array<double, 3> sk;
      for (int p = 0; p < 3; ++p) {
        const double res =
            m[p] * (uj[p] - ui[p]) - (L[3 * p] * x[0] + L[3 * p + 1] * x[1] + L[3 * p + 2] * x[2]);
        sk[p] = cs * st_.weight(k) * res;
      }
      s_[k] = sk;
      for (int p = 0; p < 3; ++p)
        for (int b = 0; b < 3; ++b) q[3 * p + b] -= sk[p] * x[b];
    }
    q_[r] = q;
    lgrad_[r] = L;
  });
  parallel_for(n_, [&](std::size_t p) {
    double acc[3] = {0, 0, 0};
    for (std::size_t t = st_.rev_begin(p); t < st_.rev_end(p); ++t) {
      const std::size_t k = st_.rev_pair(t);
      const Mat3& q = q_[st_.pair_row(k)];
      const auto& a = st_.a(k);
      const auto& m = pair_scale_[k];
      for (int c = 0; c < 3; ++c)
        acc[c] += m[c] * (q[3 * c] * a[0] + q[3 * c + 1] * a[1] + q[3 * c + 2] * a[2] + s_[k][c]);
    }
    const std::uint32_t r = st_.row_of(p);
    if (r != GradientStencil::kNoRow) {
      const Mat3& q = q_[r];
      for (std::size_t k = st_.begin(r); k < st_.end(r); ++k) {
        const auto& a = st_.a(k);
        const auto& m = pair_scale_[k];
        for (int c = 0; c < 3; ++c)
          acc[c] -= m[c] * (q[3 * c] * a[0] + q[3 * c + 1] * a[1] + q[3 * c + 2] * a[2] + s_[k][c]);
      }
      if (inertia)
        for (int c = 0; c < 3; ++c) acc[c] += v_rho_dt_[r] * u[3 * p + c];
    }
    for (int c = 0; c < 3; ++c) y[3 * p + c] = acc[c];
  });
}

void StokesStep::pressure_rhs(std::span<double> b) const {
  const bool prestressed = !v_prestress_.empty();
  // The force of row `row`'s linear terms on a neighbour through pair k,
  // component c: the pressure's -p div and a solid's prestress : L.
  auto linear_force = [&](std::size_t row, std::size_t k, int c) {
    const auto& a = st_.a(k);
    const double vp = p_[row] + v_kappa_[row] * source_[row];
    double f = vp * pair_scale_[k][c] * a[c];
    if (prestressed) {
      const Mat3& t = v_prestress_[row];
      f -= pair_scale_[k][c] * (t[3 * c] * a[0] + t[3 * c + 1] * a[1] + t[3 * c + 2] * a[2]);
    }
    return f;
  };
  parallel_for(n_, [&](std::size_t p) {
    double acc[3] = {0, 0, 0};
    for (std::size_t t = st_.rev_begin(p); t < st_.rev_end(p); ++t) {
      const std::size_t k = st_.rev_pair(t);
      const std::size_t row = st_.pair_row(k);
      for (int c = 0; c < 3; ++c) acc[c] += linear_force(row, k, c);
    }
    const std::uint32_t r = st_.row_of(p);
    if (r != GradientStencil::kNoRow) {
      for (std::size_t k = st_.begin(r); k < st_.end(r); ++k)
        for (int c = 0; c < 3; ++c) acc[c] -= linear_force(r, k, c);
    }
    for (int c = 0; c < 3; ++c) b[3 * p + c] = base_[3 * p + c] + acc[c];
  });
}

void StokesStep::compute_block_jacobi() {
  jacobi_.assign(n_, Mat3{});
  parallel_for(n_, [&](std::size_t p) {
    if (fixed_[p] == kAllFixed) return;
    Mat3 m{};
    // The Hessian block of row r's energy with respect to one particle,
    // whose component c enters L_r[c][.] with the coefficient vector
    // alpha[c] and the stabilisation residual of pair k with gamma[k][c].
    auto add_row = [&](std::size_t r, const std::array<std::array<double, 3>, 3>& alpha, auto&& gamma) {
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) {
          double h = v_eta_[r] * alpha[c][d] * alpha[d][c] + v_kappa_[r] * alpha[c][c] * alpha[d][d];
          if (c == d) h += v_eta_[r] * dot3(alpha[c].data(), alpha[c].data());
          m[3 * c + d] += h;
        }
      for (int c = 0; c < 3; ++c) {
        double g2 = 0.0;
        for (std::size_t k = st_.begin(r); k < st_.end(r); ++k) {
          const double g = gamma(k, c) - dot3(alpha[c].data(), st_.x(k).data());
          g2 += st_.weight(k) * g * g;
        }
        m[4 * c] += stab_[r] * g2;
      }
    };
    for (std::size_t t = st_.rev_begin(p); t < st_.rev_end(p); ++t) {
      const std::size_t k = st_.rev_pair(t);
      std::array<std::array<double, 3>, 3> alpha;
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) alpha[c][d] = pair_scale_[k][c] * st_.a(k)[d];
      add_row(st_.pair_row(k), alpha,
              [&](std::size_t kk, int c) { return kk == k ? pair_scale_[k][c] : 0.0; });
    }
    const std::uint32_t r = st_.row_of(p);
    if (r != GradientStencil::kNoRow) {
      std::array<std::array<double, 3>, 3> alpha{};
      for (std::size_t k = st_.begin(r); k < st_.end(r); ++k)
        for (int c = 0; c < 3; ++c)
          for (int d = 0; d < 3; ++d) alpha[c][d] -= pair_scale_[k][c] * st_.a(k)[d];
      add_row(r, alpha, [&](std::size_t kk, int c) { return -pair_scale_[kk][c]; });
      for (int c = 0; c < 3; ++c) m[4 * c] += v_rho_dt_[r];
    }
    jacobi_[p] = invert_free(m, fixed_[p]);
  });
}

void StokesStep::set_wall_factors(const ParticleSet& ps, const MpsConstants& c, const WallDistance& walls,
                                  std::span<const Vec3> body_offsets) {
  const std::size_t rows = st_.rows();
  pair_scale_.assign(rows ? st_.end(rows - 1) : 0, std::array<double, 3>{1.0, 1.0, 1.0});
  // d_i is kept from collapsing onto the surface (a particle pressed
  // against a wall would otherwise see an unbounded factor); the cap keeps
  // the deepest dummy layers from dominating a particle's gradient.
  const double d_min = 0.25 * c.spacing;
  constexpr double kMaxRatio = 4.0;
  parallel_for(rows, [&](std::size_t r) {
    const std::size_t i = st_.row_particle(r);
    for (std::size_t k = st_.begin(r); k < st_.end(r); ++k) {
      const std::uint32_t j = st_.neighbor(k);
      if (ps.role[j] == ParticleRole::Fluid || fixed_[j] == 0) continue;
      const std::size_t b = ps.body[j];
      const double di = std::max(d_min, walls(b, ps.position(i), body_offsets[b]));
      const double dj = std::max(0.0, -walls(b, ps.position(j), body_offsets[b]));
      const double factor = 1.0 + std::min(kMaxRatio, dj / di);
      for (int comp = 0; comp < 3; ++comp)
        if (fixed_[j] >> comp & 1) pair_scale_[k][comp] = factor;
    }
  });
}

int StokesStep::pcg(std::span<double> u, std::span<const double> b, double tol, int max_it, double& rel_res) {
  const std::size_t m = 3 * n_;
  r_.resize(m);
  z_.resize(m);
  d_.resize(m);
  ad_.resize(m);
  auto mask = [&](std::span<double> v) {
    parallel_for(n_, [&](std::size_t p) {
      for (int c = 0; c < 3; ++c)
        if (fixed_[p] >> c & 1) v[3 * p + c] = 0.0;
    });
  };
  auto precondition = [&](std::span<const double> in, std::span<double> out) {
    parallel_for(n_, [&](std::size_t p) {
      const Mat3& j = jacobi_[p];
      const double* x = &in[3 * p];
      for (int c = 0; c < 3; ++c)
        out[3 * p + c] = j[3 * c] * x[0] + j[3 * c + 1] * x[1] + j[3 * c + 2] * x[2];
    });
  };
  // Reference: the residual with the free components at zero, i.e. the
  // whole load (walls' motion, gravity, pressure, inertia), so a warm start
  // is not over-solved.
  std::vector<double> zero_free(u.begin(), u.end());
  parallel_for(n_, [&](std::size_t p) {
    for (int c = 0; c < 3; ++c)
      if (!(fixed_[p] >> c & 1)) zero_free[3 * p + c] = 0.0;
  });
  apply(zero_free, r_, true);
  parallel_for(m, [&](std::size_t k) { r_[k] = b[k] - r_[k]; });
  mask(r_);
  const double ref = std::sqrt(masked_dot(r_, r_));
  apply(u, r_, true);
  parallel_for(m, [&](std::size_t k) { r_[k] = b[k] - r_[k]; });
  mask(r_);
  double rnorm = std::sqrt(masked_dot(r_, r_));
  if (ref == 0.0 || rnorm <= tol * ref) {
    rel_res = ref > 0 ? rnorm / ref : 0.0;
    return 0;
  }
  precondition(r_, z_);
  std::copy(z_.begin(), z_.end(), d_.begin());
  double rz = masked_dot(r_, z_);
  int it = 0;
  while (it < max_it) {
    ++it;
    apply(d_, ad_, true);
    mask(ad_);
    const double dad = masked_dot(d_, ad_);
    if (!(dad > 0.0)) break;
    const double alpha = rz / dad;
    parallel_for(m, [&](std::size_t k) {
      u[k] += alpha * d_[k];
      r_[k] -= alpha * ad_[k];
    });
    rnorm = std::sqrt(masked_dot(r_, r_));
    if (rnorm <= tol * ref) break;
    precondition(r_, z_);
    const double rz_new = masked_dot(r_, z_);
    const double beta = rz_new / rz;
    rz = rz_new;
    parallel_for(m, [&](std::size_t k) { d_[k] = z_[k] + beta * d_[k]; });
  }
  rel_res = rnorm / ref;
  return it;
}

void StokesStep::compute_reactions(const ParticleSet& ps) {
  reaction_p_.assign(n_, Vec3{0, 0, 0});
  reaction_v_.assign(n_, Vec3{0, 0, 0});
  parallel_for(n_, [&](std::size_t p) {
    if (ps.role[p] == ParticleRole::Fluid) return;
    Vec3 fp{0, 0, 0}, fv{0, 0, 0};
    for (std::size_t t = st_.rev_begin(p); t < st_.rev_end(p); ++t) {
      const std::size_t k = st_.rev_pair(t);
      const std::size_t r = st_.pair_row(k);
      const auto& a = st_.a(k);
      const Mat3& q = q_[r];
      const double pen = v_kappa_[r] * (lgrad_[r][0] + lgrad_[r][4] + lgrad_[r][8]);
      const auto& m = pair_scale_[k];
      for (int c = 0; c < 3; ++c) {
        // Viscous part: dE/dL without the penalty's isotropic part.
        double qa = q[3 * c] * a[0] + q[3 * c + 1] * a[1] + q[3 * c + 2] * a[2] - pen * a[c];
        if (!v_prestress_.empty()) {
          const Mat3& ps_t = v_prestress_[r];
          qa += ps_t[3 * c] * a[0] + ps_t[3 * c + 1] * a[1] + ps_t[3 * c + 2] * a[2];
        }
        fv[c] -= m[c] * (qa + s_[k][c]);
        fp[c] += m[c] * p_[r] * a[c];  // p_ already holds the updated V p = V (p_old - kappa div)
      }
    }
    reaction_p_[p] = fp;
    reaction_v_[p] = fv;
  });
}

void StokesStep::mark_given_rows() {
  const std::size_t rows = st_.rows();
  given_rows_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) {
    given_rows_[r] = fixed_[st_.row_particle(r)] == kAllFixed ? 1 : 0;
    // No constraint, so no penalty either: it would pull the free
    // neighbours towards a divergence that nothing asks of them.
    if (given_rows_[r]) v_kappa_[r] = 0.0;
  }
}

StokesResult StokesStep::solve(ParticleSet& ps, const NeighborList& nl, const ParticleProperties& props,
                               const MpsConstants& c, const Vec3& g, double dt, const ConsistentSettings& s,
                               std::span<const std::uint8_t> fixed_components, const WallDistance& walls,
                               std::span<const Vec3> body_offsets, std::span<const std::uint8_t> surface,
                               const SolidTerms& solid) {
  n_ = ps.size();
  st_.build(ps, nl, c.r_nd);
  set_coefficients(props, c, dt, s, solid);
  const std::size_t rows = st_.rows();
  fixed_.assign(fixed_components.begin(), fixed_components.end());
  for (std::size_t p = 0; p < n_; ++p)
    if (ps.role[p] != ParticleRole::Fluid && st_.rev_begin(p) == st_.rev_end(p)) fixed_[p] = kAllFixed;
  set_wall_factors(ps, c, walls, body_offsets);
  mark_given_rows();
  q_.resize(rows);
  lgrad_.resize(rows);
  s_.resize(rows ? st_.end(rows - 1) : 0);

  u_.resize(3 * n_);
  base_.assign(3 * n_, 0.0);
  b_.resize(3 * n_);
  for (std::size_t p = 0; p < n_; ++p) {
    u_[3 * p] = ps.vx[p];
    u_[3 * p + 1] = ps.vy[p];
    u_[3 * p + 2] = ps.vz[p];
    const std::uint32_t r = st_.row_of(p);
    if (r == GradientStencil::kNoRow) continue;
    for (int k = 0; k < 3; ++k) base_[3 * p + k] = v_rho_dt_[r] * (u_[3 * p + k] + dt * g[k]);
  }
  p_.resize(rows);
  for (std::size_t r = 0; r < rows; ++r) p_[r] = c.volume * ps.pressure[st_.row_particle(r)];

  compute_block_jacobi();
  const bool poisson = s.inertial_pressure && needs_inertial_schur(c, props, dt);
  if (poisson) schur_.build(st_, pair_scale_, fixed_, given_rows_, v_rho_dt_);
  divergence_.resize(rows);
  correction_.resize(rows);
  set_density_source(c, dt, poisson ? s.density_relaxation : 0.0, surface, solid.solid);
  StokesResult result;
  int cg_total = 0;
  double div_measure = 0.0;
  bool raised = false;
  for (int it = 1; it <= s.max_pressure_iterations; ++it) {
    pressure_rhs(b_);
    double rel = 0.0;
    const int its = pcg(u_, b_, s.tolerance, s.max_iterations, rel);
    cg_total += its;
    result.velocity =
        SolveStats{.iterations = cg_total, .relative_residual = rel, .converged = rel <= s.tolerance};
    // Divergence of the new velocity and the Uzawa update. This apply also
    // leaves q_, s_ and lgrad_ of the final velocity for compute_reactions.
    apply(u_, ad_, false);
    double div2 = 0.0, gam2 = 0.0;
    std::size_t constrained = 0;
    for (std::size_t r = 0; r < rows; ++r) {
      const Mat3& L = lgrad_[r];
      const double gamma = shear_rate_of(L);
      gam2 += gamma * gamma;
      // A compressible solid's row has no constraint to converge: its
      // pressure follows from the final divergence, after the loop.
      // Nor has a particle whose velocity is given (in an inlet's buffer):
      // as at a wall, the rows of the free particles beside it carry the
      // constraint. Its own would over-determine the few free particles
      // that a new jet's first layers are (several buffer rows see each).
      if (compressible_[r] || given_rows_[r]) {
        divergence_[r] = 0.0;
        continue;
      }
      const double div = L[0] + L[4] + L[8] - source_[r];
      div2 += div * div;
      ++constrained;
      divergence_[r] = div;
      p_[r] -= v_kappa_[r] * div;
    }
    if (poisson) {
      schur_.solve(divergence_, correction_);
      for (std::size_t r = 0; r < rows; ++r)
        if (!compressible_[r] && !given_rows_[r]) p_[r] -= correction_[r];
    }
    const double rms_div = constrained ? std::sqrt(div2 / double(constrained)) : 0.0;
    const double rms_gamma = rows ? std::sqrt(gam2 / double(rows)) : 0.0;
    // Relative to the flow's own rate; a body at rest is measured against a
    // volume change of 1e-9 per step.
    const double scale = std::max(rms_gamma, 1e-9 / dt);
    div_measure = rms_div / scale;
    result.pressure = SolveStats{.iterations = it, .relative_residual = div_measure, .converged = false};
    if (div_measure <= s.divergence_tolerance) {
      result.pressure.converged = true;
      break;
    }
    // A soft row beside a far stiffer one (water on a rigid soil: 1e5
    // times) shares velocities with the stiff row's penalty term, which
    // makes its own divergence all but immovable by its own small penalty:
    // the update stalls (water over the paper's soil: 0.0037 of the shear
    // rate after 400 updates). Past kStallUpdates the rows take the largest
    // penalty of their stencil for the rest of the step; the augmented
    // Lagrangian's solution does not depend on the penalty, only its
    // convergence, and a step that converges sooner is not changed.
    if (it == kStallUpdates && !raised) {
      raise_penalties_to_neighbourhood();
      compute_block_jacobi();
      raised = true;
    }
  }

  for (std::size_t r = 0; r < rows; ++r)
    if (compressible_[r]) p_[r] -= v_kappa_[r] * (lgrad_[r][0] + lgrad_[r][4] + lgrad_[r][8]);
  compute_reactions(ps);
  for (std::size_t p = 0; p < n_; ++p) {
    if (fixed_[p] == kAllFixed) continue;
    ps.vx[p] = u_[3 * p];
    ps.vy[p] = u_[3 * p + 1];
    ps.vz[p] = u_[3 * p + 2];
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t i = st_.row_particle(r);
    ps.pressure[i] = p_[r] / c.volume;
    ps.shear_rate[i] = shear_rate_of(lgrad_[r]);
  }
  return result;
}

}  // namespace mpsoil
