#include "particles/particle_set.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/parallel.hpp"
#include "core/work_split.hpp"

namespace mpsoil {

const char* to_string(ParticleRole role) {
  switch (role) {
    case ParticleRole::Fluid: return "fluid";
    case ParticleRole::Wall: return "wall";
    case ParticleRole::Dummy: return "dummy";
  }
  return "unknown";
}

ParticleSet::ParticleSet(int dimension) : dimension_(dimension) {
  if (dimension != 2 && dimension != 3) throw std::invalid_argument("ParticleSet: dimension must be 2 or 3");
}

void ParticleSet::reserve(std::size_t n) {
  for_each_field([n](auto& v) { v.reserve(n); });
}

std::size_t ParticleSet::add(const Vec3& p, ParticleRole r, std::uint16_t mat, std::uint16_t bod) {
  const std::size_t i = size();
  x.push_back(p[0]);
  y.push_back(p[1]);
  z.push_back(dimension_ == 3 ? p[2] : 0.0);
  vx.push_back(0.0);
  vy.push_back(0.0);
  vz.push_back(0.0);
  pressure.push_back(0.0);
  number_density.push_back(0.0);
  shear_rate.push_back(0.0);
  deviatoric_stress.push_back({});
  plastic_strain.push_back(0.0);
  elastic_ratio.push_back(1.0);
  pressure_increment.push_back(0.0);
  id.push_back(static_cast<std::uint32_t>(i));
  material.push_back(mat);
  body.push_back(bod);
  role.push_back(r);
  inlet_buffer.push_back(0);
  return i;
}

ParticleSet::SpareSlot::SpareSlot() = default;
ParticleSet::SpareSlot::~SpareSlot() = default;
ParticleSet::SpareSlot::SpareSlot(const SpareSlot&) {}
ParticleSet::SpareSlot& ParticleSet::SpareSlot::operator=(const SpareSlot&) { return *this; }
ParticleSet::SpareSlot::SpareSlot(SpareSlot&&) noexcept = default;
ParticleSet::SpareSlot& ParticleSet::SpareSlot::operator=(SpareSlot&&) noexcept = default;

void ParticleSet::permute(std::span<const std::uint32_t> order) {
  if (order.size() != size()) throw std::invalid_argument("ParticleSet::permute: order has the wrong size");
  const std::size_t n = size();
  if (!spare_.spare) spare_.spare = std::make_unique<ParticleSet>(dimension_);
  ParticleSet& to = *spare_.spare;
  // Calls f(field of this set, the same field of the spare) for every field.
  auto each_pair = [&](auto&& f) {
    std::apply([&](auto... field) { (f(this->*field, to.*field), ...); }, fields());
  };
  // Sized once: later reorderings of as many particles change nothing here.
  each_pair([n](auto&, auto& spare) { spare.resize(n); });
  // The gathers of every field in one region, by one split of the threads'
  // measured rates (core/work_split.hpp).
  static WorkSplit split;
  split_for(split, n, n > kParallelMinItems, [&](std::size_t b, std::size_t e) {
    each_pair([&](const auto& from, auto& spare) {
      for (std::size_t k = b; k < e; ++k) spare[k] = from[order[k]];
    });
  });
  each_pair([](auto& field, auto& spare) { field.swap(spare); });
}

void ParticleSet::erase_flagged(std::span<const unsigned char> remove) {
  if (remove.size() != size()) throw std::invalid_argument("ParticleSet::erase_flagged: flags have the wrong size");
  const std::size_t n = size();
  for_each_field([&](auto& v) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!remove[i]) v[kept++] = v[i];
    v.resize(kept);
  });
}

void ParticleSet::renumber_ids() {
  for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<std::uint32_t>(i);
}

std::size_t ParticleSet::count(ParticleRole r) const {
  return static_cast<std::size_t>(std::count(role.begin(), role.end(), r));
}

std::size_t ParticleSet::memory_bytes() const {
  std::size_t bytes = 0;
  for_each_field([&](const auto& v) { bytes += v.capacity() * sizeof(v[0]); });
  if (spare_.spare) bytes += spare_.spare->memory_bytes();
  return bytes;
}

}  // namespace mpsoil
