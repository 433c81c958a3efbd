#include "geometry/mesh_bodies.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "geometry/mesh_distance.hpp"
#include "geometry/mesh_inside.hpp"
#include "geometry/wall_layers.hpp"

namespace mpsoil {

namespace {

void check_three_d(const ParticleSet& particles, const Lattice& lattice, const char* who) {
  validate(lattice);
  if (particles.dimension() != 3 || lattice.dimension != 3)
    throw std::invalid_argument(fmt::format("{}: mesh bodies are 3-D (particles {}-D, lattice {}-D)", who,
                                            particles.dimension(), lattice.dimension));
}

// Index of the block point (i, j, k), x fastest.
std::size_t block_index(const LatticeBlock& b, std::int64_t i, std::int64_t j, std::int64_t k) {
  return static_cast<std::size_t>(((k - b.range[2].first) * b.range[1].count() + (j - b.range[1].first)) *
                                      b.range[0].count() +
                                  (i - b.range[0].first));
}

// Appends the points whose code is non-zero, in lattice order; code − 1 is the ParticleRole.
std::array<std::size_t, 3> append_coded(ParticleSet& particles, const Lattice& lattice, const LatticeBlock& b,
                                        const std::vector<unsigned char>& code, std::uint16_t material,
                                        std::uint16_t body) {
  const auto chosen = static_cast<std::size_t>(std::count_if(code.begin(), code.end(), [](unsigned char c) { return c != 0; }));
  particles.reserve(particles.size() + chosen);
  std::array<std::size_t, 3> counts{};
  std::size_t n = 0;
  for (std::int64_t k = b.range[2].first; k <= b.range[2].last; ++k)
    for (std::int64_t j = b.range[1].first; j <= b.range[1].last; ++j)
      for (std::int64_t i = b.range[0].first; i <= b.range[0].last; ++i, ++n)
        if (code[n] != 0) {
          const auto role = static_cast<ParticleRole>(code[n] - 1);
          particles.add(lattice.point(i, j, k), role, material, body);
          ++counts[static_cast<std::size_t>(role)];
        }
  return counts;
}

void check_block_size(const LatticeBlock& b) {
  constexpr std::uint64_t kMaxPoints = std::uint64_t{1} << 32;
  if (b.count() >= kMaxPoints)
    throw InputError(fmt::format("mesh body: its bounding box holds {} x {} x {} lattice points, too many; use a "
                                 "coarser spacing or check the mesh unit",
                                 b.range[0].count(), b.range[1].count(), b.range[2].count()));
}

}  // namespace

LatticeBlock mesh_block(const TriangleMesh& mesh, const Lattice& lattice) {
  if (mesh.vertices.empty()) return lattice_block(lattice, {0, 0, 0}, {0, 0, 0});
  Vec3 lo = mesh.vertices[0], hi = lo;
  for (const auto& v : mesh.vertices)
    for (std::size_t a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
  const double h = lattice.spacing;
  const LatticeBlock b = lattice_block(lattice, lo - Vec3{h, h, h}, hi + Vec3{h, h, h});
  check_block_size(b);
  return b;
}

std::size_t fill_mesh(ParticleSet& particles, const TriangleMesh& mesh, bool open_mesh, const Lattice& lattice,
                      ParticleRole role, std::uint16_t material, std::uint16_t body) {
  check_three_d(particles, lattice, "fill_mesh");
  const LatticeBlock b = mesh_block(mesh, lattice);
  std::vector<unsigned char> code = MeshInside(mesh, lattice, open_mesh).block_mask(b);
  const auto as_code = static_cast<unsigned char>(static_cast<unsigned>(role) + 1);
  for (auto& c : code) c = c ? as_code : 0;
  const auto counts = append_coded(particles, lattice, b, code, material, body);
  return counts[0] + counts[1] + counts[2];
}

WallCounts add_mesh_wall(ParticleSet& particles, const TriangleMesh& mesh, bool open_mesh, const Lattice& lattice,
                         int wall_layers, int dummy_layers, std::uint16_t material, std::uint16_t body) {
  check_three_d(particles, lattice, "add_mesh_wall");
  if (wall_layers < 0 || dummy_layers < 0 || wall_layers + dummy_layers == 0)
    throw InputError(fmt::format("add_mesh_wall: layer counts must be non-negative and not both zero (wall {}, "
                                 "dummy {})",
                                 wall_layers, dummy_layers));
  const LatticeBlock b = mesh_block(mesh, lattice);
  std::vector<unsigned char> code = MeshInside(mesh, lattice, open_mesh).block_mask(b);
  const double h = lattice.spacing;
  const MeshDistance depth(mesh, h * static_cast<double>(wall_layers + dummy_layers));
  const std::int64_t slices = b.range[2].count();
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t s = 0; s < slices; ++s) {
    const std::int64_t k = b.range[2].first + s;
    for (std::int64_t j = b.range[1].first; j <= b.range[1].last; ++j)
      for (std::int64_t i = b.range[0].first; i <= b.range[0].last; ++i) {
        unsigned char& c = code[block_index(b, i, j, k)];
        if (c == 0) continue;
        const auto role = layer_role(depth.distance(lattice.point(i, j, k)), h, wall_layers, dummy_layers);
        c = role ? static_cast<unsigned char>(static_cast<unsigned>(*role) + 1) : 0;
      }
  }
  const auto counts = append_coded(particles, lattice, b, code, material, body);
  return {counts[static_cast<std::size_t>(ParticleRole::Wall)], counts[static_cast<std::size_t>(ParticleRole::Dummy)]};
}

std::size_t remove_fluid_inside(ParticleSet& particles, const TriangleMesh& mesh, bool open_mesh,
                                const Lattice& lattice) {
  check_three_d(particles, lattice, "remove_fluid_inside");
  const LatticeBlock b = mesh_block(mesh, lattice);
  const MeshInside inside(mesh, lattice, open_mesh);
  const std::vector<unsigned char> mask = inside.block_mask(b);
  const std::size_t n = particles.size();
  std::vector<unsigned char> remove(n, 0);
  const auto sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > 16384)
  for (std::ptrdiff_t q = 0; q < sn; ++q) {
    const auto p = static_cast<std::size_t>(q);
    if (particles.role[p] != ParticleRole::Fluid) continue;
    const Vec3 x = particles.position(p);
    std::array<std::int64_t, 3> idx{};
    bool in_block = true, on_lattice = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const double t = std::round((x[a] - lattice.origin[a]) / lattice.spacing - 0.5);
      if (!(t >= static_cast<double>(b.range[a].first) && t <= static_cast<double>(b.range[a].last))) {
        in_block = false;
        break;
      }
      idx[a] = static_cast<std::int64_t>(t);
      on_lattice = on_lattice && lattice.coordinate(static_cast<int>(a), idx[a]) == x[a];
    }
    if (!in_block) continue;  // outside the mesh's bounds
    const bool in = on_lattice ? mask[block_index(b, idx[0], idx[1], idx[2])] != 0 : inside.contains(x);
    remove[p] = in ? 1 : 0;
  }
  const auto removed = static_cast<std::size_t>(std::count(remove.begin(), remove.end(), 1));
  if (removed > 0) {
    particles.erase_flagged(remove);
    particles.renumber_ids();
  }
  return removed;
}

}  // namespace mpsoil
