// CAD import benchmarks (issue 6, target: a body of 1e6 particles filled from
// a mesh of 1e5 triangles in <= 5 s on 2 cores). The mesh is a closed UV
// sphere of 224 x 224 facets (99 904 triangles) of radius 62 l0, which holds
// about 1.0e6 lattice points:
//   BM_FillSphereMesh       inside test + particle append (fill_mesh)
//   BM_MeshWallSphere       wall + dummy layers inside it (add_mesh_wall, 2 + 1 layers)
//   BM_ImportSphere         binary STL parse + mesh check (weld, edges, orientation)
// Wall-clock time (UseRealTime): the work runs on OpenMP threads. Counters:
//   particles/s, triangles.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "geometry/mesh_bodies.hpp"
#include "geometry/mesh_check.hpp"
#include "geometry/stl_reader.hpp"

using namespace mpsoil;

namespace {

constexpr double kL0 = 1.0e-3;
constexpr double kRadius = 62.0 * kL0;
constexpr int kSegments = 224;

// Outward triangles of a UV sphere (poles as triangle fans).
std::vector<Triangle> uv_sphere(double r, int n) {
  auto at = [&](int i, int k) {
    const double theta = std::numbers::pi * k / n, phi = 2.0 * std::numbers::pi * i / n;
    return Vec3{r * std::sin(theta) * std::cos(phi) + 0.3 * kL0, r * std::sin(theta) * std::sin(phi) + 0.1 * kL0,
                r * std::cos(theta) + 0.2 * kL0};
  };
  std::vector<Triangle> t;
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      if (k > 0) t.push_back({at(i, k), at(i, k + 1), at(j, k)});
      if (k < n - 1) t.push_back({at(j, k), at(i, k + 1), at(j, k + 1)});
    }
  return t;
}

const TriangleMesh& sphere_mesh() {
  static const TriangleMesh m = [] {
    TriangleSoup s;
    s.triangles = uv_sphere(kRadius, kSegments);
    return check_mesh(s).mesh;
  }();
  return m;
}

std::string sphere_stl() {
  const auto tris = uv_sphere(kRadius, kSegments);
  std::string s(80, ' ');
  const auto n = static_cast<std::uint32_t>(tris.size());
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : tris) {
    float f[12] = {0, 0, 0};
    for (std::size_t v = 0; v < 3; ++v)
      for (std::size_t a = 0; a < 3; ++a) f[3 + 3 * v + a] = static_cast<float>(t[v][a]);
    s.append(reinterpret_cast<const char*>(f), sizeof f);
    s.append(2, '\0');
  }
  return s;
}

void BM_FillSphereMesh(benchmark::State& state) {
  const TriangleMesh& mesh = sphere_mesh();
  const Lattice lattice{3, kL0, {0, 0, 0}};
  std::size_t n = 0;
  for (auto _ : state) {
    ParticleSet ps(3);
    n = fill_mesh(ps, mesh, false, lattice, ParticleRole::Fluid, 0, 0);
    benchmark::DoNotOptimize(ps.x.data());
  }
  state.counters["particles"] = static_cast<double>(n);
  state.counters["triangles"] = static_cast<double>(mesh.triangles.size());
  state.counters["particles/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_FillSphereMesh)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MeshWallSphere(benchmark::State& state) {
  const TriangleMesh& mesh = sphere_mesh();
  const Lattice lattice{3, kL0, {0, 0, 0}};
  std::size_t n = 0;
  for (auto _ : state) {
    ParticleSet ps(3);
    n = add_mesh_wall(ps, mesh, false, lattice, 2, 1, 0, 0).total();
    benchmark::DoNotOptimize(ps.x.data());
  }
  state.counters["particles"] = static_cast<double>(n);
  state.counters["particles/s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_MeshWallSphere)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ImportSphere(benchmark::State& state) {
  const std::string bytes = sphere_stl();
  std::size_t n = 0;
  for (auto _ : state) {
    const MeshCheck c = check_mesh(parse_stl(bytes, "sphere.stl"));
    n = c.mesh.triangles.size();
    benchmark::DoNotOptimize(c.volume);
  }
  state.counters["triangles"] = static_cast<double>(n);
}
BENCHMARK(BM_ImportSphere)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
