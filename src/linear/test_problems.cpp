#include "linear/test_problems.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace mpsoil::linear {

namespace {

struct Offset3 {
  int dx, dy, dz;
  double w;
  std::int64_t linear;  // dx + nx (dy + ny dz)
};

double default_radius(int dim) { return dim == 2 ? 4.0 : 3.1; }

// splitmix64: a portable hash, so generated problems are the same on every
// platform and standard library (std distributions are not).
std::uint64_t mix(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}
double uniform01(std::uint64_t seed, std::uint64_t i) {
  return static_cast<double>(mix(mix(seed) ^ i) >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace

LatticeSums lattice_sums(int dim, double radius) {
  if (dim != 2 && dim != 3) throw std::invalid_argument("lattice_sums: dim must be 2 or 3");
  if (!(radius > 0.0)) throw std::invalid_argument("lattice_sums: radius must be positive");
  const int m = static_cast<int>(std::ceil(radius));
  const double r2max = radius * radius;
  LatticeSums s;
  double sw = 0.0, swr2 = 0.0;
  const int mz = dim == 3 ? m : 0;
  for (int k = -mz; k <= mz; ++k)
    for (int j = -m; j <= m; ++j)
      for (int i = -m; i <= m; ++i) {
        const double r2 = double(i * i + j * j + k * k);
        if (r2 == 0.0 || r2 >= r2max) continue;
        const double w = radius / std::sqrt(r2) - 1.0;
        sw += w;
        swr2 += w * r2;
        ++s.neighbours;
      }
  s.n0 = sw;
  s.lambda = swr2 / sw;
  return s;
}

TestProblem make_problem(const ProblemSpec& spec) {
  const int dim = spec.dim;
  if (dim != 2 && dim != 3) throw std::invalid_argument("make_problem: dim must be 2 or 3");
  const std::int64_t nx = spec.nx, ny = spec.ny, nz = dim == 3 ? spec.nz : 1;
  const std::int64_t nvert = dim == 3 ? nz : ny;
  if (nx < 1 || ny < 1 || nz < 1 || spec.dirichlet_layers < 1 || spec.dirichlet_layers >= nvert)
    throw std::invalid_argument("make_problem: lattice too small for its Dirichlet layers");
  const double radius = spec.radius > 0.0 ? spec.radius : default_radius(dim);
  const LatticeSums ls = lattice_sums(dim, radius);

  const bool visc = spec.kind == ProblemKind::viscosity;
  const double l0 = visc ? spec.l0 : 1.0;
  // a_ij = coef * eta_ij * w_ij, coef = 2d / (n0 lambda l0^2)
  const double coef = 2.0 * dim / (ls.n0 * ls.lambda * l0 * l0);
  const double shift = visc ? spec.density / spec.dt : 0.0;

  const std::int64_t npoints = nx * ny * nz;
  // Dirichlet layers are the top of the vertical (slowest) axis, so the
  // unknowns are exactly the first n lattice points: column = lattice index.
  const std::int64_t per_layer = dim == 3 ? nx * ny : nx;
  const std::int64_t n = npoints - spec.dirichlet_layers * per_layer;

  // Viscosity of every lattice point (Dirichlet ones included: they couple).
  std::vector<double> eta;
  if (visc) {
    eta.assign(static_cast<std::size_t>(npoints), spec.eta_rigid);
    const double eta_fluid = spec.eta_rigid / spec.viscosity_ratio;
    const double cx = 0.5 * double(nx - 1), cy = 0.5 * double(ny - 1), cz = 0.5 * double(nz - 1);
    const double rb = 0.3 * double(dim == 3 ? std::min({nx, ny, nz}) : std::min(nx, ny));
    for (std::int64_t p = 0; p < npoints; ++p) {
      const std::int64_t i = p % nx, j = (p / nx) % ny, k = p / (nx * ny);
      bool rigid = true;
      if (spec.field == ViscosityField::blob) {
        const double dx = double(i) - cx, dy = double(j) - cy, dz = dim == 3 ? double(k) - cz : 0.0;
        rigid = dx * dx + dy * dy + dz * dz <= rb * rb;
      } else if (spec.field == ViscosityField::random_half) {
        rigid = uniform01(spec.seed ^ 0xE7A, static_cast<std::uint64_t>(p)) < 0.5;
      }
      eta[static_cast<std::size_t>(p)] = rigid ? spec.eta_rigid : eta_fluid;
    }
  }

  // Stencil sorted by linear offset, so rows come out column-sorted.
  std::vector<Offset3> stencil;
  {
    const int m = static_cast<int>(std::ceil(radius));
    const int mz = dim == 3 ? m : 0;
    for (int k = -mz; k <= mz; ++k)
      for (int j = -m; j <= m; ++j)
        for (int i = -m; i <= m; ++i) {
          const double r2 = double(i * i + j * j + k * k);
          if (r2 >= radius * radius) continue;
          const double w = r2 == 0.0 ? 0.0 : radius / std::sqrt(r2) - 1.0;
          stencil.push_back({i, j, k, w, i + nx * (j + ny * k)});
        }
    std::sort(stencil.begin(), stencil.end(), [](const Offset3& a, const Offset3& b) { return a.linear < b.linear; });
  }

  TestProblem tp;
  tp.n0 = ls.n0;
  tp.lambda = ls.lambda;
  tp.name = describe(spec);
  CsrMatrix& a = tp.a;
  a.begin_assembly(static_cast<std::size_t>(n), static_cast<std::size_t>(n));
  auto inside = [&](std::int64_t p, const Offset3& o) {
    const std::int64_t i = p % nx + o.dx, j = (p / nx) % ny + o.dy, k = p / (nx * ny) + o.dz;
    return i >= 0 && i < nx && j >= 0 && j < ny && k >= 0 && k < nz;
  };
  // Pass 1: row sizes (diagonal + neighbours that are unknowns).
#pragma omp parallel for schedule(static)
  for (std::int64_t p = 0; p < n; ++p) {
    std::size_t c = 0;
    for (const Offset3& o : stencil)
      if (inside(p, o) && p + o.linear < n) ++c;  // includes the centre (w = 0)
    a.set_row_size(static_cast<std::size_t>(p), c);
  }
  a.finish_sizes();
  // Pass 2: fill. Neighbours in the Dirichlet layers only add to the diagonal.
#pragma omp parallel for schedule(static)
  for (std::int64_t p = 0; p < n; ++p) {
    auto cols = a.row_cols_mut(static_cast<std::size_t>(p));
    auto vals = a.row_vals_mut(static_cast<std::size_t>(p));
    std::size_t q = 0, diag_pos = 0;
    double diag = shift;
    for (const Offset3& o : stencil) {
      if (!inside(p, o)) continue;
      const std::int64_t nb = p + o.linear;
      if (o.linear == 0) {
        diag_pos = q;
        cols[q] = static_cast<Index>(p);
        vals[q++] = 0.0;
        continue;
      }
      double aij = coef * o.w;
      if (visc) {
        const double ei = eta[static_cast<std::size_t>(p)], ej = eta[static_cast<std::size_t>(nb)];
        aij *= 2.0 * ei * ej / (ei + ej);
      }
      diag += aij;
      if (nb < n) {
        cols[q] = static_cast<Index>(nb);
        vals[q++] = -aij;
      }
    }
    vals[diag_pos] = diag;
  }
  tp.b.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i)
    tp.b[static_cast<std::size_t>(i)] = 2.0 * uniform01(spec.seed, static_cast<std::uint64_t>(i)) - 1.0;
  return tp;
}

ProblemSpec lattice_for(ProblemKind kind, int dim, std::size_t unknowns, ViscosityField field) {
  ProblemSpec s;
  s.kind = kind;
  s.dim = dim;
  s.field = field;
  const double target = static_cast<double>(unknowns);
  int side = 4;
  // Smallest side whose unknown count reaches the target.
  while (true) {
    const double u = dim == 3 ? double(side) * side * (side - s.dirichlet_layers)
                              : double(side) * (side - s.dirichlet_layers);
    if (u >= target) break;
    ++side;
  }
  s.nx = s.ny = side;
  s.nz = dim == 3 ? side : 1;
  return s;
}

std::string to_string(ProblemKind k) { return k == ProblemKind::pressure ? "pressure" : "viscosity"; }

std::string to_string(ViscosityField f) {
  switch (f) {
    case ViscosityField::uniform: return "uniform";
    case ViscosityField::blob: return "blob";
    case ViscosityField::random_half: return "random_half";
  }
  return "unknown";
}

std::string describe(const ProblemSpec& s) {
  std::string kind = to_string(s.kind);
  if (s.kind == ProblemKind::viscosity) {
    kind += "-" + to_string(s.field);
    if (s.field != ViscosityField::uniform) kind += fmt::format("-x{:g}", s.viscosity_ratio);
  }
  if (s.dim == 3) return fmt::format("{}-3d-{}x{}x{}", kind, s.nx, s.ny, s.nz);
  return fmt::format("{}-2d-{}x{}", kind, s.nx, s.ny);
}

}  // namespace mpsoil::linear
