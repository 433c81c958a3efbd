#include "particles/particle_set.hpp"

#include <algorithm>
#include <stdexcept>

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
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &pressure, &number_density}) v->reserve(n);
  id.reserve(n);
  material.reserve(n);
  body.reserve(n);
  role.reserve(n);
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
  id.push_back(static_cast<std::uint32_t>(i));
  material.push_back(mat);
  body.push_back(bod);
  role.push_back(r);
  return i;
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
#pragma omp parallel for schedule(static) if (n > 65536)
  for (std::ptrdiff_t k = 0; k < n; ++k) scratch[static_cast<std::size_t>(k)] = v[order[static_cast<std::size_t>(k)]];
  v.swap(scratch);
}
}  // namespace

void ParticleSet::permute(std::span<const std::uint32_t> order) {
  if (order.size() != size()) throw std::invalid_argument("ParticleSet::permute: order has the wrong size");
  std::vector<double> d;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &pressure, &number_density}) apply_order(*v, order, d);
  std::vector<std::uint32_t> u32;
  apply_order(id, order, u32);
  std::vector<std::uint16_t> u16;
  apply_order(material, order, u16);
  apply_order(body, order, u16);
  std::vector<ParticleRole> r;
  apply_order(role, order, r);
}

std::size_t ParticleSet::count(ParticleRole r) const {
  return static_cast<std::size_t>(std::count(role.begin(), role.end(), r));
}

std::size_t ParticleSet::memory_bytes() const {
  std::size_t bytes = 0;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &pressure, &number_density}) bytes += v->capacity() * sizeof(double);
  bytes += id.capacity() * sizeof(std::uint32_t);
  bytes += (material.capacity() + body.capacity()) * sizeof(std::uint16_t);
  bytes += role.capacity() * sizeof(ParticleRole);
  return bytes;
}

}  // namespace mpsoil
