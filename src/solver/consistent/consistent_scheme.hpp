#pragma once
// The consistent scheme (theory §4): one implicit, coupled velocity-pressure
// solve per step in the energy form (solver/consistent/stokes_step.hpp),
// with the full viscous stress 2 eta D, a traction-free surface and the
// wall forces as exact reactions. Its settings are [consistent]
// (solver/consistent/consistent_settings.hpp).
#include <memory>
#include <vector>

#include "solver/consistent/consistent_settings.hpp"
#include "solver/consistent/stokes_step.hpp"
#include "solver/consistent/stress_memory_step.hpp"
#include "solver/consistent/wall_distance.hpp"
#include "solver/free_surface.hpp"
#include "solver/particle_shifting.hpp"
#include "solver/scheme.hpp"

namespace mpsoil {

class ConsistentScheme final : public SolverScheme {
 public:
  // Throws InputError for a free-slip wall that is not a flat plate.
  explicit ConsistentScheme(const SchemeSetup& setup);
  static std::unique_ptr<SolverScheme> create(const SchemeSetup& setup);

  std::string_view name() const override { return "consistent"; }
  // Implicit in velocity and pressure: no limit of its own.
  double stability_limit(const SimulationState& state, double courant) const override;
  double limit_step(double dt, const ParticleProperties& props) const override;
  void step(StepContext& ctx, double dt, double stability_limit) override;
  void after_neighbor_rebuild(StepContext&) override {}
  // The reactions of the last solve (zero before the first step).
  std::vector<BodyForce> body_forces(const SimulationState& state, const NeighborList& nl,
                                     const ParticleProperties& props) const override;
  bool at_resumable_step() const override { return true; }

  const ConsistentSettings& settings() const { return settings_; }

 private:
  std::vector<std::uint8_t> fixed_components(const ParticleSet& ps) const;
  StokesResult solve(StepContext& ctx, double dt);
  void check_converged(const StokesResult& res, const SimulationState& state) const;
  void store_reactions(const ParticleSet& ps);
  // Where inertia matters: the free-surface flags of the density source,
  // and particle shifting at x^n (before the solve, on the step's own
  // neighbour list). Leaves surface_ empty where it does not.
  void prepare_inertial_step(StepContext& ctx, double dt);

  ConsistentSettings settings_;
  bool continue_on_failure_ = false;
  MpsConstants consts_;
  Vec3 gravity_{};
  int dimension_ = 3;
  bool shear_dependent_ = false;
  WallDistance wall_distance_;
  std::vector<int> free_slip_axis_;  // per body: the normal axis of a free-slip plate, or -1
  std::vector<BodyForce> forces_;
  StokesStep stokes_;
  StressMemoryStep stress_memory_;
  SolidTerms solid_;  // the stress memory's terms of this step
  FreeSurfaceSettings surface_settings_;
  std::vector<std::uint8_t> surface_;  // free-surface flags of this step, or empty
  std::vector<std::uint8_t> held_;     // surface flags, and set where a particle does not shift
  ParticleShifting shifting_;
};

}  // namespace mpsoil
