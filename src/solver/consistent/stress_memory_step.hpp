#pragma once
// The stress memory of the elasto-viscoplastic soils in the consistent
// scheme (theory §2b): a particle's deviatoric stress at the end of a step
// is S = S_n + dt (W S_n - S_n W) + 2 G dt D' (Jaumann rate), returned to
// the yield surface where it lies outside. The coupled solve takes it in
// its energy form, linearised with the last step's return ratio beta:
//
//   S(D) ~ beta (S_n + 2 G dt D'),
//
// i.e. a viscosity beta G dt and a prestress beta S_n — exact while the
// particle is elastic (beta = 1), and at a steady plastic flow. After the
// solve the stored stress is the return map of the step's own velocity
// gradient, so the linearisation's error of one step never accumulates.
// A compressible soil (nu < 0.5) adds the bulk term p = p_n - K dt div u
// in place of the divergence constraint.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "models/material_spec.hpp"
#include "models/stress_memory.hpp"
#include "particles/particle_set.hpp"
#include "solver/consistent/stokes_step.hpp"
#include "solver/particle_properties.hpp"

namespace mpsoil {

class StressMemoryStep {
 public:
  explicit StressMemoryStep(std::span<const MaterialSpec> materials);
  // Whether any material has a stress memory.
  bool active() const { return active_; }
  // Whether particle i carries a stress (a fluid particle of such a material).
  bool carries_stress(const ParticleSet& ps, std::size_t i) const { return active_ && model_of(ps, i); }
  // Before the solve: the viscosity of every stress-memory particle becomes
  // beta G dt, and its pressure (the start of the pressure iteration) is
  // extrapolated by the last step's increment; returns the solve's solid
  // terms (empty when inactive).
  SolidTerms prepare(ParticleSet& ps, ParticleProperties& props, double dt);
  // After the solve: S, xi and beta of every stress-memory particle from
  // the velocity gradient of its stencil row.
  void advance(ParticleSet& ps, const StokesStep& stokes, double dt) const;

 private:
  const StressMemoryModel* model_of(const ParticleSet& ps, std::size_t i) const;

  bool active_ = false;
  std::vector<const StressMemoryModel*> models_;  // per material; null: no stress memory
  std::vector<std::array<double, 9>> prestress_;  // per particle [Pa]
  std::vector<double> bulk_stiffness_;            // per particle, K dt [Pa*s]; 0: incompressible
  std::vector<double> start_pressure_;            // per particle, p_n before the extrapolation [Pa]
  std::vector<std::uint8_t> solid_;               // per particle, 1: carries a stress
};

}  // namespace mpsoil
