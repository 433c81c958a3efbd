#pragma once
// All per-particle state, as a structure of arrays: each field is one
// contiguous vector, so a loop over particles streams only the fields it
// needs. The neighbour search reorders particles by cell for locality; the
// stable `id` survives every reordering and is what output and restarts use.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <tuple>
#include <vector>

#include "core/vec.hpp"

namespace mpsoil {

// What a particle does in the discretisation (theory §3).
enum class ParticleRole : std::uint8_t {
  Fluid = 0,  // moves with the flow (water, soil)
  Wall = 1,   // rigid boundary particle that takes part in the pressure solve
  Dummy = 2,  // rigid boundary particle that only completes the number density
};

const char* to_string(ParticleRole role);

class ParticleSet {
 public:
  explicit ParticleSet(int dimension = 3);

  int dimension() const { return dimension_; }
  std::size_t size() const { return id.size(); }
  bool empty() const { return id.empty(); }

  void reserve(std::size_t n);
  // Appends one particle at rest with zero pressure; returns its index.
  std::size_t add(const Vec3& position, ParticleRole role, std::uint16_t material,
                  std::uint16_t body);

  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }

  // Reorders every field so that new index k holds old particle order[k].
  // `order` must be a permutation of 0..size()-1.
  void permute(std::span<const std::uint32_t> order);

  // Removes the particles whose flag in `remove` is non-zero, keeping the
  // order of the rest and their ids: a run removes particles (outlets), and
  // everything keyed by id (wall patches, fault reports, frames) must keep
  // naming the same particle.
  void erase_flagged(std::span<const unsigned char> remove);
  // Sets id[i] = i. For the set-up only, which builds the bodies with dense
  // ids 0..size()-1 (tables by id, such as the wall patches, rely on it for
  // the set-up's particles); a running simulation never renumbers.
  void renumber_ids();

 private:
  // Every per-particle field, as pointers to members, in one fixed order.
  static constexpr auto fields() {
    return std::tuple{&ParticleSet::x,
                      &ParticleSet::y,
                      &ParticleSet::z,
                      &ParticleSet::vx,
                      &ParticleSet::vy,
                      &ParticleSet::vz,
                      &ParticleSet::pressure,
                      &ParticleSet::number_density,
                      &ParticleSet::shear_rate,
                      &ParticleSet::deviatoric_stress,
                      &ParticleSet::plastic_strain,
                      &ParticleSet::elastic_ratio,
                      &ParticleSet::id,
                      &ParticleSet::material,
                      &ParticleSet::body,
                      &ParticleSet::role,
                      &ParticleSet::inlet_buffer};
  }

 public:
  // Calls f(vector&) for every per-particle field. Every operation that must
  // touch all fields (reorder, erase, reserve, checkpoint) goes through
  // this, so a new field is added in one place only: fields().
  template <class F>
  void for_each_field(F&& f) {
    std::apply([&](auto... field) { (f(this->*field), ...); }, fields());
  }
  template <class F>
  void for_each_field(F&& f) const {
    std::apply([&](auto... field) { (f(this->*field), ...); }, fields());
  }

  std::size_t count(ParticleRole role) const;
  // Bytes held by the particle arrays and permute()'s spare copy of them
  // (capacity, not size).
  std::size_t memory_bytes() const;

  // Positions [m] and velocities [m/s]; z and vz stay 0 in 2-D.
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> pressure;        // [Pa]
  std::vector<double> number_density;  // n_i [-], theory §3
  // sqrt(2 D:D) of the last step's velocity [1/s]: the shear-dependent
  // models take their viscosity from it (lagged by one step), so it is
  // state a restart must carry.
  std::vector<double> shear_rate;
  // The stress memory of the elasto-viscoplastic soils (models/stress_memory.hpp):
  // deviatoric stress S (xx, yy, zz, xy, yz, xz) [Pa], accumulated plastic
  // shear strain xi [-], and |S|/|S_trial| of the last step (1: elastic),
  // which the next step's linearisation takes. Zero, zero and 1 for every
  // other material.
  std::vector<std::array<double, 6>> deviatoric_stress;
  std::vector<double> plastic_strain;
  std::vector<double> elastic_ratio;
  // The change of pressure over the last step [Pa] of a stress-memory
  // soil: an elastic solid's pressure grows with its load, and the next
  // step's pressure iteration starts from p + this change.
  std::vector<double> pressure_increment;
  // Stable particle id, 0-based: the set-up's particles are 0..n-1, and
  // particles made during a run (inlets) take the next free id
  // (SimulationState::next_id); removed ids are never reused.
  std::vector<std::uint32_t> id;
  std::vector<std::uint16_t> material; // index into the scenario's material list
  std::vector<std::uint16_t> body;     // index into the scenario's body list
  std::vector<ParticleRole> role;
  // k + 1 while a fluid particle is held at the velocity of inlet k (its
  // buffer zone, simulation/inflow.hpp), 0 otherwise.
  std::vector<std::uint16_t> inlet_buffer;

 private:
  // The arrays permute() gathers into and then swaps with the fields: kept
  // from one reordering to the next, so that a reordering allocates and
  // zeroes nothing (a fresh array for every field, zeroed on one thread
  // while the other waited, was about 1 % of a 2-D dam-break step). Scratch,
  // not state: a copy of the set starts without it, and a checkpoint never
  // sees it.
  struct SpareSlot {
    std::unique_ptr<ParticleSet> spare;  // only its fields are used
    SpareSlot();
    ~SpareSlot();
    SpareSlot(const SpareSlot&);
    SpareSlot& operator=(const SpareSlot&);
    SpareSlot(SpareSlot&&) noexcept;
    SpareSlot& operator=(SpareSlot&&) noexcept;
  };

  int dimension_;
  SpareSlot spare_;
};

}  // namespace mpsoil
