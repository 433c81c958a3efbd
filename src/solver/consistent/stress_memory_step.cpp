#include "solver/consistent/stress_memory_step.hpp"

#include <cmath>

namespace mpsoil {

namespace {

using Mat3 = std::array<double, 9>;

Mat3 full(const SymTensor& s) { return {s[0], s[3], s[5], s[3], s[1], s[4], s[5], s[4], s[2]}; }

}  // namespace

StressMemoryStep::StressMemoryStep(std::span<const MaterialSpec> materials) {
  for (const MaterialSpec& m : materials) {
    models_.push_back(m.instance ? m.instance->stress_memory() : nullptr);
    active_ = active_ || models_.back() != nullptr;
  }
}

const StressMemoryModel* StressMemoryStep::model_of(const ParticleSet& ps, std::size_t i) const {
  if (ps.role[i] != ParticleRole::Fluid) return nullptr;
  return models_[ps.material[i]];
}

SolidTerms StressMemoryStep::prepare(ParticleSet& ps, ParticleProperties& props, double dt) {
  if (!active_) return {};
  const std::size_t n = ps.size();
  prestress_.assign(n, Mat3{});
  bulk_stiffness_.assign(n, 0.0);
  start_pressure_.assign(ps.pressure.begin(), ps.pressure.end());
  solid_.assign(n, 0);
  double eta_max = props.max_viscosity, eta_min = props.min_viscosity;
  for (std::size_t i = 0; i < n; ++i) {
    const StressMemoryModel* model = model_of(ps, i);
    if (!model) continue;
    solid_[i] = 1;
    const double beta = ps.elastic_ratio[i];
    props.viscosity[i] = beta * model->shear_modulus() * dt;
    eta_max = std::max(eta_max, props.viscosity[i]);
    eta_min = std::min(eta_min, props.viscosity[i]);
    Mat3 s = full(ps.deviatoric_stress[i]);
    for (double& c : s) c *= beta;
    prestress_[i] = s;
    if (std::isfinite(model->bulk_modulus())) {
      bulk_stiffness_[i] = model->bulk_modulus() * dt;
    } else {
      // The Uzawa iteration converges from wherever it starts; starting
      // where a steady loading takes it saves most of its updates (the
      // elastic rise of a UCT: 2 updates a step instead of 4).
      ps.pressure[i] = start_pressure_[i] + ps.pressure_increment[i];
    }
  }
  props.max_viscosity = eta_max;
  props.min_viscosity = eta_min;
  return SolidTerms{.prestress = prestress_, .bulk_stiffness = bulk_stiffness_, .solid = solid_};
}

void StressMemoryStep::advance(ParticleSet& ps, const StokesStep& stokes, double dt) const {
  if (!active_) return;
  const GradientStencil& st = stokes.stencil();
  const auto rows = static_cast<std::ptrdiff_t>(st.rows());
#pragma omp parallel for schedule(static) if (rows > 2048)
  for (std::ptrdiff_t rr = 0; rr < rows; ++rr) {
    const auto r = static_cast<std::size_t>(rr);
    const std::size_t i = st.row_particle(r);
    const StressMemoryModel* model = model_of(ps, i);
    if (!model) continue;
    const Mat3& L = stokes.velocity_gradient(r);  // L[3p + b] = d u_p / d x_b
    const double third_div = (L[0] + L[4] + L[8]) / 3.0;
    const double g2dt = 2.0 * model->shear_modulus() * dt;
    const Mat3 s = full(ps.deviatoric_stress[i]);
    // W S - S W with W = (L - L^T)/2, the Jaumann rotation of S.
    auto w = [&](int a, int b) { return 0.5 * (L[3 * a + b] - L[3 * b + a]); };
    auto spin_term = [&](int a, int b) {
      double acc = 0.0;
      for (int k = 0; k < 3; ++k) acc += w(a, k) * s[3 * k + b] - s[3 * a + k] * w(k, b);
      return acc;
    };
    auto trial = [&](int a, int b) {
      const double d = 0.5 * (L[3 * a + b] + L[3 * b + a]) - (a == b ? third_div : 0.0);
      return s[3 * a + b] + dt * spin_term(a, b) + g2dt * d;
    };
    const SymTensor t{trial(0, 0), trial(1, 1), trial(2, 2), trial(0, 1), trial(1, 2), trial(0, 2)};
    // Rounding keeps the trace of S from staying exactly zero; it is no
    // part of a deviatoric stress.
    SymTensor dev = t;
    const double mean = (t[0] + t[1] + t[2]) / 3.0;
    for (int k = 0; k < 3; ++k) dev[k] -= mean;
    const StressUpdate u = model->return_map(dev, ps.plastic_strain[i], dt);
    ps.deviatoric_stress[i] = u.stress;
    ps.plastic_strain[i] = u.plastic_strain;
    ps.elastic_ratio[i] = u.elastic_ratio;
    ps.pressure_increment[i] = ps.pressure[i] - start_pressure_[i];
  }
}

}  // namespace mpsoil
