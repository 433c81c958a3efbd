#include "geometry/body_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include "core/error.hpp"
#include "geometry/wall_layers.hpp"

namespace mpsoil {

namespace {

void check_dimensions(const ParticleSet& particles, const Shape& shape, const Lattice& lattice, const char* who) {
  validate(lattice);
  if (particles.dimension() != lattice.dimension || shape.dimension() != lattice.dimension)
    throw std::invalid_argument(fmt::format("{}: dimension mismatch (particles {}, lattice {}, shape {})", who,
                                            particles.dimension(), lattice.dimension, shape.dimension()));
}

void check_layers(int wall_layers, int dummy_layers, const char* who) {
  if (wall_layers < 0 || dummy_layers < 0)
    throw InputError(fmt::format("{}: layer counts must be non-negative (wall {}, dummy {})", who, wall_layers,
                                 dummy_layers));
}


// Runs classify(point) -> optional<ParticleRole> over every lattice point of
// `block` in parallel, one outermost-axis slice per task, and appends the
// accepted points in lattice order. Returns the number appended per role.
// Each slice keeps only its accepted points, packed as (index within the
// slice << 2 | role) in 4 bytes, so the scratch memory stays small next to
// the particle arrays (first touch of fresh memory is what costs here).
template <class Classify>
std::array<std::size_t, 3> emit(ParticleSet& particles, const Lattice& lattice, const LatticeBlock& block,
                                const Classify& classify, std::uint16_t material, std::uint16_t body) {
  const bool three_d = lattice.dimension == 3;
  const LatticeRange outer = three_d ? block.range[2] : block.range[1];
  const LatticeRange middle = three_d ? block.range[1] : LatticeRange{0, 0};
  const LatticeRange inner = block.range[0];
  const std::int64_t slices = outer.count();
  const std::int64_t row = inner.count();
  if (middle.count() * row >= (std::int64_t{1} << 30))
    throw InputError(fmt::format("geometry: a lattice slice of {} x {} points is too large; use a coarser spacing "
                                 "or a smaller shape",
                                 row, middle.count()));
  auto point = [&](std::int64_t o, std::int64_t m, std::int64_t i) {
    return three_d ? lattice.point(i, m, o) : lattice.point(i, o, 0);
  };
  std::vector<std::vector<std::uint32_t>> found(static_cast<std::size_t>(std::max<std::int64_t>(slices, 0)));

#pragma omp parallel for schedule(dynamic, 1) if (block.count() > 16384)
  for (std::int64_t s = 0; s < slices; ++s) {
    auto& out = found[static_cast<std::size_t>(s)];
    const std::int64_t o = outer.first + s;
    std::uint32_t local = 0;
    for (std::int64_t m = middle.first; m <= middle.last; ++m)
      for (std::int64_t i = inner.first; i <= inner.last; ++i, ++local)
        if (const std::optional<ParticleRole> r = classify(point(o, m, i)))
          out.push_back(local << 2 | static_cast<std::uint32_t>(*r));
  }

  std::size_t total = 0;
  for (const auto& f : found) total += f.size();
  particles.reserve(particles.size() + total);
  std::array<std::size_t, 3> counts{};
  for (std::int64_t s = 0; s < slices; ++s)
    for (const std::uint32_t code : found[static_cast<std::size_t>(s)]) {
      const auto role = static_cast<ParticleRole>(code & 3u);
      const std::int64_t local = code >> 2;
      particles.add(point(outer.first + s, middle.first + local / row, inner.first + local % row), role, material,
                    body);
      ++counts[static_cast<std::size_t>(role)];
    }
  return counts;
}

// Lattice block of a shape's bounds, widened by one spacing on each side so
// that points on the boundary are always tested.
LatticeBlock candidate_block(const Shape& shape, const Lattice& lattice) {
  const Box b = shape.bounds();
  const double h = lattice.spacing;
  return lattice_block(lattice, b.lo() - Vec3{h, h, h}, b.hi() + Vec3{h, h, h});
}

WallCounts wall_counts(const std::array<std::size_t, 3>& c) {
  return {c[static_cast<std::size_t>(ParticleRole::Wall)], c[static_cast<std::size_t>(ParticleRole::Dummy)]};
}

}  // namespace

std::size_t fill_shape(ParticleSet& particles, const Shape& shape, const Lattice& lattice, ParticleRole role,
                       std::uint16_t material, std::uint16_t body) {
  check_dimensions(particles, shape, lattice, "fill_shape");
  const auto classify = [&](const Vec3& p) -> std::optional<ParticleRole> {
    if (shape.contains(p)) return role;
    return std::nullopt;
  };
  const auto c = emit(particles, lattice, candidate_block(shape, lattice), classify, material, body);
  return c[0] + c[1] + c[2];
}

WallCounts add_solid_wall(ParticleSet& particles, const Shape& solid, const Lattice& lattice, int wall_layers,
                          int dummy_layers, std::uint16_t material, std::uint16_t body) {
  check_dimensions(particles, solid, lattice, "add_solid_wall");
  check_layers(wall_layers, dummy_layers, "add_solid_wall");
  const double h = lattice.spacing;
  const auto classify = [&](const Vec3& p) -> std::optional<ParticleRole> {
    if (!solid.contains(p)) return std::nullopt;
    return layer_role(solid.depth(p), h, wall_layers, dummy_layers);
  };
  return wall_counts(emit(particles, lattice, candidate_block(solid, lattice), classify, material, body));
}

unsigned parse_faces(std::string_view text) {
  unsigned mask = 0;
  std::size_t pos = 0;
  const auto is_sep = [](char c) { return c == ',' || std::isspace(static_cast<unsigned char>(c)) != 0; };
  bool any = false, none = false;
  while (pos < text.size()) {
    while (pos < text.size() && is_sep(text[pos])) ++pos;
    std::size_t end = pos;
    while (end < text.size() && !is_sep(text[end])) ++end;
    if (end == pos) break;
    const std::string_view item = text.substr(pos, end - pos);
    pos = end;
    std::string lower(item);
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "none") {
      none = true;
      continue;
    }
    if (lower.size() != 2 || (lower[0] != '+' && lower[0] != '-') || lower[1] < 'x' || lower[1] > 'z')
      throw InputError(fmt::format("faces: '{}' is not a face; expected one of -x, +x, -y, +y, -z, +z", item));
    mask |= face_bit(lower[1] - 'x', lower[0] == '+');
    any = true;
  }
  if (none && any) throw InputError(fmt::format("faces: 'none' cannot be combined with faces in '{}'", text));
  return mask;
}

std::string format_faces(unsigned mask) {
  std::string out;
  for (int axis = 0; axis < 3; ++axis)
    for (const bool positive : {false, true})
      if ((mask & face_bit(axis, positive)) != 0u) {
        if (!out.empty()) out += ',';
        out += positive ? '+' : '-';
        out += static_cast<char>('x' + axis);
      }
  return out.empty() ? std::string("none") : out;
}

WallCounts add_container_wall(ParticleSet& particles, const Box& interior, unsigned open_faces_mask,
                              const Lattice& lattice, int wall_layers, int dummy_layers, std::uint16_t material,
                              std::uint16_t body) {
  check_dimensions(particles, interior, lattice, "add_container_wall");
  check_layers(wall_layers, dummy_layers, "add_container_wall");
  const int dim = lattice.dimension;
  const unsigned valid = (1u << (2 * dim)) - 1u;
  if ((open_faces_mask & ~valid) != 0u)
    throw InputError(fmt::format("add_container_wall: open faces '{}' do not exist in {}-D",
                                 format_faces(open_faces_mask & ~valid), dim));

  const double h = lattice.spacing;
  const double reach = h * static_cast<double>(wall_layers + dummy_layers);
  std::array<bool, 3> open_lo{}, open_hi{};
  Vec3 lo = interior.lo(), hi = interior.hi();
  for (int a = 0; a < dim; ++a) {
    const auto s = static_cast<std::size_t>(a);
    open_lo[s] = (open_faces_mask & face_bit(a, false)) != 0u;
    open_hi[s] = (open_faces_mask & face_bit(a, true)) != 0u;
    // No wall beyond an open face; a closed face gets `reach` of wall.
    if (!open_lo[s]) lo[s] -= reach;
    if (!open_hi[s]) hi[s] += reach;
  }

  const double tol = interior.tolerance();
  const Vec3& ilo = interior.lo();
  const Vec3& ihi = interior.hi();
  const auto classify = [&](const Vec3& p) -> std::optional<ParticleRole> {
    bool outside = false;
    double gap = 0.0;  // L∞ distance to the interior extended through its open faces
    for (int a = 0; a < dim; ++a) {
      const auto s = static_cast<std::size_t>(a);
      if (p[s] < ilo[s] - tol) {
        if (open_lo[s]) continue;
        outside = true;
        gap = std::max(gap, ilo[s] - p[s]);
      } else if (p[s] >= ihi[s] - tol) {
        if (open_hi[s]) continue;
        outside = true;
        gap = std::max(gap, p[s] - ihi[s]);
      }
    }
    if (!outside) return std::nullopt;
    return layer_role(gap, h, wall_layers, dummy_layers);
  };
  return wall_counts(emit(particles, lattice, lattice_block(lattice, lo, hi), classify, material, body));
}

std::size_t remove_fluid_inside(ParticleSet& particles, const Shape& solid) {
  if (solid.dimension() != particles.dimension())
    throw std::invalid_argument(fmt::format("remove_fluid_inside: dimension mismatch (particles {}, shape {})",
                                            particles.dimension(), solid.dimension()));
  const std::size_t n = particles.size();
  std::vector<unsigned char> remove(n, 0);
  const auto sn = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (sn > 16384)
  for (std::ptrdiff_t k = 0; k < sn; ++k) {
    const auto i = static_cast<std::size_t>(k);
    remove[i] = particles.role[i] == ParticleRole::Fluid && solid.contains(particles.position(i)) ? 1 : 0;
  }
  const auto removed = static_cast<std::size_t>(std::count(remove.begin(), remove.end(), 1));
  if (removed == 0) return 0;

  particles.erase_flagged(remove);
  particles.renumber_ids();
  return removed;
}

}  // namespace mpsoil
