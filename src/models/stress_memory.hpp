#pragma once
// Models whose stress has a memory: an elasto-viscoplastic soil carries its
// deviatoric stress and its accumulated plastic shear strain per particle
// from step to step (state a restart needs: ParticleSet), instead of taking
// its stress from the rate of the present step alone as a viscous fluid
// does. The scheme advances them (solver/consistent/stress_memory_step.hpp);
// the model says how: the elastic moduli and the return to the yield
// surface.
#include <array>
#include <cmath>

namespace mpsoil {

// A symmetric tensor by its six components: xx, yy, zz, xy, yz, xz.
using SymTensor = std::array<double, 6>;

// sqrt(J2) = sqrt(S:S / 2) of a deviatoric tensor: the shear stress of the
// Bingham law (|tau| = eta gamma_dot with gamma_dot = sqrt(2 D:D)), so that
// the elastic and the viscous states measure stress alike.
inline double equivalent_shear(const SymTensor& s) {
  return std::sqrt(0.5 * (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]) + s[3] * s[3] + s[4] * s[4] + s[5] * s[5]);
}

struct StressUpdate {
  SymTensor stress{};           // deviatoric stress at the end of the step [Pa]
  double plastic_strain = 0.0;  // accumulated plastic shear strain (engineering, sqrt(2 Dp:Dp) dt summed)
  // |S| / |S_trial|: 1 while elastic, below 1 once the step has yielded.
  // The next step's linearisation (S ~ ratio (S_n + 2 G dt D')) uses it.
  double elastic_ratio = 1.0;
};

class StressMemoryModel {
 public:
  virtual ~StressMemoryModel() = default;
  virtual double shear_modulus() const = 0;  // G [Pa]
  // Bulk modulus K [Pa]; infinity: incompressible (the pressure is solved
  // for, as for the fluids).
  virtual double bulk_modulus() const = 0;
  // The yield stress in the sqrt(J2) measure [Pa] at a plastic strain.
  virtual double yield_stress_at(double plastic_strain) const = 0;
  // The end-of-step state from the elastic trial stress S_n + 2 G dt D'
  // (rotated by the objective rate), the plastic strain at the step's start
  // and the step length.
  virtual StressUpdate return_map(const SymTensor& trial, double plastic_strain, double dt) const = 0;
};

}  // namespace mpsoil
