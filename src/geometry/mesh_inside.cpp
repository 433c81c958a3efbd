#include "geometry/mesh_inside.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.hpp"

namespace mpsoil {

namespace {

__extension__ typedef __int128 Wide;
using Int = MeshInside::Int;

// Grid of snapped coordinates: 2^16 steps per l0; lattice index k sits at (2k + 1)·2^15.
constexpr int kStepsPerSpacingLog2 = 16;
constexpr Int kHalfSpacing = Int{1} << (kStepsPerSpacingLog2 - 1);
constexpr Int kSpacing = Int{1} << kStepsPerSpacingLog2;
// Largest |snapped coordinate|: keeps every product below in 128 bits (|A| < 2^115).
constexpr double kMaxSnapped = 68719476736.0;  // 2^36 = 2^20 l0

Int lattice_coordinate(std::int64_t k) { return (2 * k + 1) * kHalfSpacing; }

Int floor_div(Int a, Int b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }
Wide ceil_div(Wide a, Wide b) {  // b > 0
  return a / b + ((a % b != 0) && (a > 0));
}

// Sign of the edge function of (a → b) at the point p moved by (ε, ε²).
int perturbed_side(Int ax, Int ay, Int bx, Int by, Int px, Int py) {
  const Int ux = bx - ax, uy = by - ay;
  const Wide e = Wide{ux} * (py - ay) - Wide{uy} * (px - ax);
  if (e != 0) return e > 0 ? 1 : -1;
  if (uy != 0) return uy < 0 ? 1 : -1;
  if (ux != 0) return ux > 0 ? 1 : -1;
  return 0;
}

// The crossing of a column at (pa, pb) with a triangle projected on axes
// (a, b), ray along axis c: sign +1 if the triangle faces +c, and the height
// c = A / D exactly (D > 0).
struct Crossing {
  int sign;
  Wide numerator;
  Wide denominator;
};

using Axes = std::array<std::size_t, 3>;  // column axes a, b and ray axis c; a cyclic permutation of x, y, z
constexpr std::array<Axes, 3> kAxes = {Axes{0, 1, 2}, Axes{1, 2, 0}, Axes{2, 0, 1}};

std::optional<Crossing> cross_column(const MeshInside::Point& p0, const MeshInside::Point& p1,
                                     const MeshInside::Point& p2, const Axes& ax, Int pa, Int pb) {
  const auto [a, b, c] = ax;
  const Int e1a = p1[a] - p0[a], e1b = p1[b] - p0[b], e2a = p2[a] - p0[a], e2b = p2[b] - p0[b];
  Wide d = Wide{e1a} * e2b - Wide{e1b} * e2a;
  if (d == 0) return std::nullopt;  // seen edge-on: no interior to cross
  const int s = d > 0 ? 1 : -1;
  if (perturbed_side(p0[a], p0[b], p1[a], p1[b], pa, pb) != s) return std::nullopt;
  if (perturbed_side(p1[a], p1[b], p2[a], p2[b], pa, pb) != s) return std::nullopt;
  if (perturbed_side(p2[a], p2[b], p0[a], p0[b], pa, pb) != s) return std::nullopt;
  const Int da = pa - p0[a], db = pb - p0[b];
  // Barycentric weights times d of corners 1 and 2.
  const Wide w1 = Wide{da} * e2b - Wide{db} * e2a;
  const Wide w2 = Wide{e1a} * db - Wide{e1b} * da;
  Wide n = w1 * (p1[c] - p0[c]) + w2 * (p2[c] - p0[c]);
  if (d < 0) d = -d, n = -n;
  return Crossing{s, Wide{p0[c]} * d + n, d};
}

// Smallest lattice index k whose coordinate is ≥ the crossing height.
std::int64_t first_index_not_below(const Crossing& x) {
  const Wide b = Wide{kHalfSpacing} * x.denominator;
  return static_cast<std::int64_t>(ceil_div(x.numerator - b, 2 * b));
}

}  // namespace

MeshInside::MeshInside(const TriangleMesh& mesh, const Lattice& lattice, bool open_mesh)
    : lattice_(lattice), open_(open_mesh), quantum_(lattice.spacing / static_cast<double>(kSpacing)) {
  validate(lattice);
  if (lattice.dimension != 3) throw InputError("a mesh body needs a 3-D scenario");
  vertices_.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) vertices_.push_back(snap(v, true));
  triangles_ = mesh.triangles;
  for (std::size_t pass = 0; pass < (open_ ? 3u : 1u); ++pass) buckets_[pass] = make_buckets(pass);
}

MeshInside::Buckets MeshInside::make_buckets(std::size_t pass) const {
  const Axes& ax = kAxes[pass];
  Buckets g;
  if (vertices_.empty()) return g;
  Int lo_a = vertices_[0][ax[0]], hi_a = lo_a, lo_b = vertices_[0][ax[1]], hi_b = lo_b;
  for (const auto& v : vertices_) {
    lo_a = std::min(lo_a, v[ax[0]]), hi_a = std::max(hi_a, v[ax[0]]);
    lo_b = std::min(lo_b, v[ax[1]]), hi_b = std::max(hi_b, v[ax[1]]);
  }
  // Cells of about one spacing, fewer where the mesh has few triangles for its size.
  const double area = (static_cast<double>(hi_a - lo_a) + 1.0) * (static_cast<double>(hi_b - lo_b) + 1.0);
  const double cells_wanted = std::clamp(2.0 * static_cast<double>(triangles_.size()), 1.0, 1048576.0);
  g.cell = std::max<Int>(kSpacing, static_cast<Int>(std::ceil(std::sqrt(area / cells_wanted))));
  g.origin_a = lo_a, g.origin_b = lo_b;
  g.na = (hi_a - lo_a) / g.cell + 1, g.nb = (hi_b - lo_b) / g.cell + 1;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> pairs;
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& f = triangles_[t];
    Int a0 = vertices_[f[0]][ax[0]], a1 = a0, b0 = vertices_[f[0]][ax[1]], b1 = b0;
    for (const auto v : f) {
      a0 = std::min(a0, vertices_[v][ax[0]]), a1 = std::max(a1, vertices_[v][ax[0]]);
      b0 = std::min(b0, vertices_[v][ax[1]]), b1 = std::max(b1, vertices_[v][ax[1]]);
    }
    for (Int cb = (b0 - lo_b) / g.cell; cb <= (b1 - lo_b) / g.cell; ++cb)
      for (Int ca = (a0 - lo_a) / g.cell; ca <= (a1 - lo_a) / g.cell; ++ca)
        pairs.emplace_back(static_cast<std::uint64_t>(cb * g.na + ca), static_cast<std::uint32_t>(t));
  }
  std::sort(pairs.begin(), pairs.end());
  const auto cells = static_cast<std::size_t>(g.na * g.nb);
  g.start.assign(cells + 1, 0);
  for (const auto& pr : pairs) ++g.start[pr.first + 1];
  for (std::size_t c = 0; c < cells; ++c) g.start[c + 1] += g.start[c];
  g.triangles.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) g.triangles[i] = pairs[i].second;
  return g;
}

MeshInside::Point MeshInside::snap(const Vec3& p, bool mesh_vertex) const {
  Point s{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double t = (p[a] - lattice_.origin[a]) / quantum_;
    if (!(std::abs(t) <= kMaxSnapped)) {
      if (mesh_vertex)
        throw InputError(fmt::format("mesh: vertex ({:g}, {:g}, {:g}) m lies farther than 2^20 particle spacings "
                                     "({:g} m) from the origin; check the mesh unit and translation",
                                     p[0], p[1], p[2], std::ldexp(lattice_.spacing, 20)));
      s[a] = t > 0 ? static_cast<Int>(kMaxSnapped) : -static_cast<Int>(kMaxSnapped);  // far outside any mesh
      continue;
    }
    s[a] = std::llround(t);
  }
  return s;
}

std::vector<unsigned char> MeshInside::block_mask(const LatticeBlock& block) const {
  const std::int64_t nx = block.range[0].count(), ny = block.range[1].count();
  const auto total = static_cast<std::size_t>(block.count());
  std::vector<std::int32_t> score(total, 0);
  std::vector<unsigned char> mask(total, 0);
  if (total == 0) return mask;
  const std::array<std::int64_t, 3> stride = {1, nx, nx * ny};

  const std::size_t passes = open_ ? 3 : 1;
  for (std::size_t pass = 0; pass < passes; ++pass) {
    const Axes& ax = kAxes[pass];
    const LatticeRange ra = block.range[ax[0]], rb = block.range[ax[1]], rc = block.range[ax[2]];
    const std::int64_t na = ra.count(), nb = rb.count(), nc = rc.count();
    const auto columns = static_cast<std::size_t>(na * nb);

    // Crossings as (column, index of the first lattice point not below it, sign).
    struct Hit {
      std::uint32_t column;
      std::int32_t level;  // in [0, nc]: the crossing is above points 0 .. level − 1 of the column
      std::int32_t sign;
    };
    std::vector<Hit> hits;
    const auto nt = static_cast<std::ptrdiff_t>(triangles_.size());
#pragma omp parallel
    {
      std::vector<Hit> local;
#pragma omp for schedule(dynamic, 256) nowait
      for (std::ptrdiff_t t = 0; t < nt; ++t) {
        const auto& f = triangles_[static_cast<std::size_t>(t)];
        const Point& p0 = vertices_[f[0]];
        const Point& p1 = vertices_[f[1]];
        const Point& p2 = vertices_[f[2]];
        const Int amin = std::min({p0[ax[0]], p1[ax[0]], p2[ax[0]]}), amax = std::max({p0[ax[0]], p1[ax[0]], p2[ax[0]]});
        const Int bmin = std::min({p0[ax[1]], p1[ax[1]], p2[ax[1]]}), bmax = std::max({p0[ax[1]], p1[ax[1]], p2[ax[1]]});
        const std::int64_t ia0 = std::max(ra.first, -floor_div(-(amin - kHalfSpacing), kSpacing));
        const std::int64_t ia1 = std::min(ra.last, floor_div(amax - kHalfSpacing, kSpacing));
        const std::int64_t ib0 = std::max(rb.first, -floor_div(-(bmin - kHalfSpacing), kSpacing));
        const std::int64_t ib1 = std::min(rb.last, floor_div(bmax - kHalfSpacing, kSpacing));
        for (std::int64_t ib = ib0; ib <= ib1; ++ib)
          for (std::int64_t ia = ia0; ia <= ia1; ++ia) {
            const auto x = cross_column(p0, p1, p2, ax, lattice_coordinate(ia), lattice_coordinate(ib));
            if (!x) continue;
            const std::int64_t level = std::clamp<std::int64_t>(first_index_not_below(*x) - rc.first, 0, nc);
            local.push_back({static_cast<std::uint32_t>((ib - rb.first) * na + (ia - ra.first)),
                             static_cast<std::int32_t>(level), x->sign});
          }
      }
#pragma omp critical
      hits.insert(hits.end(), local.begin(), local.end());
    }

    // Bucket the crossings by column (counting sort).
    std::vector<std::size_t> start(columns + 1, 0);
    for (const Hit& h : hits) ++start[h.column + 1];
    for (std::size_t i = 0; i < columns; ++i) start[i + 1] += start[i];
    std::vector<Hit> sorted(hits.size());
    {
      std::vector<std::size_t> fill(start.begin(), start.end() - 1);
      for (const Hit& h : hits) sorted[fill[h.column]++] = h;
    }
    hits.clear();
    hits.shrink_to_fit();

    const auto ncols = static_cast<std::ptrdiff_t>(columns);
#pragma omp parallel
    {
      std::vector<std::int32_t> at_level(static_cast<std::size_t>(nc) + 1);
#pragma omp for schedule(dynamic, 64)
      for (std::ptrdiff_t col = 0; col < ncols; ++col) {
        const auto cu = static_cast<std::size_t>(col);
        if (start[cu] == start[cu + 1]) continue;
        std::fill(at_level.begin(), at_level.end(), 0);
        std::int32_t all = 0;
        for (std::size_t h = start[cu]; h < start[cu + 1]; ++h) {
          at_level[static_cast<std::size_t>(sorted[h].level)] += sorted[h].sign;
          all += sorted[h].sign;
        }
        const std::int64_t ia = col % na, ib = col / na;
        const std::int64_t base = ia * stride[ax[0]] + ib * stride[ax[1]];
        std::int32_t above = 0;  // winding number seen by the ray towards +c
        for (std::int64_t k = nc - 1; k >= 0; --k) {
          above += at_level[static_cast<std::size_t>(k) + 1];
          // Open meshes add the ray towards −c too: −(crossings below) = above − all.
          const std::int32_t w = open_ ? 2 * above - all : above;
          if (w != 0) score[static_cast<std::size_t>(base + k * stride[ax[2]])] += w;
        }
      }
    }
  }
  const std::int32_t threshold = open_ ? 3 : 1;
  for (std::size_t i = 0; i < total; ++i) mask[i] = score[i] >= threshold ? 1 : 0;
  return mask;
}

bool MeshInside::contains(const Vec3& p) const {
  const Point q = snap(p, false);
  std::int32_t score = 0;
  const std::size_t passes = open_ ? 3 : 1;
  for (std::size_t pass = 0; pass < passes; ++pass) {
    const Axes& ax = kAxes[pass];
    const Buckets& g = buckets_[pass];
    if (q[ax[0]] < g.origin_a || q[ax[1]] < g.origin_b) continue;  // no triangle projects here
    const Int ca = (q[ax[0]] - g.origin_a) / g.cell, cb = (q[ax[1]] - g.origin_b) / g.cell;
    if (ca >= g.na || cb >= g.nb) continue;
    const auto cell = static_cast<std::size_t>(cb * g.na + ca);
    std::int32_t above = 0, all = 0;
    for (std::uint64_t i = g.start[cell]; i < g.start[cell + 1]; ++i) {
      const auto& f = triangles_[g.triangles[i]];
      const auto x = cross_column(vertices_[f[0]], vertices_[f[1]], vertices_[f[2]], ax, q[ax[0]], q[ax[1]]);
      if (!x) continue;
      all += x->sign;
      if (x->numerator > Wide{q[ax[2]]} * x->denominator) above += x->sign;
    }
    score += open_ ? 2 * above - all : above;
  }
  return score >= (open_ ? 3 : 1);
}

}  // namespace mpsoil
