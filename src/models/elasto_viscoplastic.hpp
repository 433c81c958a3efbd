#pragma once
#include "models/material_model.hpp"
#include "models/stress_memory.hpp"

namespace mpsoil {

// Elasto-viscoplastic soil with strain softening (docs/theory.md §2b): a
// hypoelastic solid (shear modulus G, Jaumann rate) below the von Mises
// yield surface sqrt(J2) = k(xi), the Bingham law of the `bingham` model
// beyond it (sqrt(J2) = k(xi) + eta_p gamma_dot_p, the overstress form of
// Perzyna / Duvaut-Lions), and a yield stress that softens with the
// accumulated plastic shear strain xi (Einav & Randolph 2005):
//
//   k(xi) = [d_rem + (1 - d_rem) exp(-3 xi / xi_95)] k_peak.
//
// k_peak is yield_stress itself (criterion "von_mises_shear": the strength
// in simple shear, as in the Bingham law) or 2 yield_stress / sqrt(3)
// ("von_mises_compression": matched to Tresca in triaxial compression, so
// that yield_stress is the undrained shear strength s_u = q_u / 2).
class ElastoViscoplasticModel final : public MaterialModel, public StressMemoryModel {
 public:
  struct Parameters {
    double shear_modulus = 0.0;
    double poisson_ratio = 0.5;
    double yield_stress = 0.0;  // as declared: tau_y of the criterion's convention
    double plastic_viscosity = 0.0;
    double remoulded_ratio = 1.0;
    double softening_strain = 1.0;  // xi_95; unused while remoulded_ratio = 1
    bool compression_convention = false;
  };
  explicit ElastoViscoplasticModel(const Parameters& p);

  std::string_view name() const override { return "elasto_viscoplastic"; }
  // The Bingham viscosity of the flowing state, eta_p + k/gamma: what the
  // soil is once it flows (the stress-memory step replaces it by its own
  // linearisation while the soil is solid).
  double viscosity(double shear_rate) const override;
  double max_viscosity() const override;
  const StressMemoryModel* stress_memory() const override { return this; }

  double shear_modulus() const override { return p_.shear_modulus; }
  double bulk_modulus() const override;
  double yield_stress_at(double plastic_strain) const override;
  StressUpdate return_map(const SymTensor& trial, double plastic_strain, double dt) const override;

  // The peak yield stress in the sqrt(J2) measure [Pa].
  double peak_shear_yield() const { return peak_; }

  static const params::Schema& schema();
  static std::unique_ptr<MaterialModel> create(const params::ParamValues& values);

 private:
  Parameters p_;
  double peak_;
};

}  // namespace mpsoil
