#include "app/resource_check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/resource.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

#include "core/error.hpp"
#include "geometry/mesh_import.hpp"
#include "geometry/nozzle.hpp"

namespace mpsoil::app {

namespace fs = std::filesystem;

namespace {

using std::numbers::pi;

// Extent of [lo, hi) on each active axis.
std::array<double, 3> extents(const Vec3& lo, const Vec3& hi, int dim) {
  std::array<double, 3> e{1.0, 1.0, 1.0};
  for (int a = 0; a < dim; ++a) e[a] = std::max(0.0, hi[a] - lo[a]);
  return e;
}

double box_volume(const std::array<double, 3>& e) { return e[0] * e[1] * e[2]; }

// A box grown (t > 0) or shrunk (t < 0) by t on each of its faces that
// `faces` holds (bit 2 axis: the - face, 2 axis + 1: the + face), never below 0.
double offset_box_volume(std::array<double, 3> e, double t, int dim, unsigned faces = ~0u) {
  for (int a = 0; a < dim; ++a) {
    const int n = ((faces >> (2 * a)) & 1u) + ((faces >> (2 * a + 1)) & 1u);
    e[a] = std::max(0.0, e[a] + n * t);
  }
  return box_volume(e);
}

double mesh_volume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const Vec3& a = m.vertices[t[0]];
    const Vec3& b = m.vertices[t[1]];
    const Vec3& c = m.vertices[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return std::abs(v) / 6.0;
}

// The body's own volume (area in 2-D) and its axis-aligned hull.
struct BodyGeometry {
  double volume = 0;
  std::array<double, 3> hull{};
};

BodyGeometry geometry_of(const BodySpec& b, int dim) {
  BodyGeometry g;
  switch (b.shape) {
    case ShapeKind::Box:
      g.hull = extents(b.min, b.max, dim);
      g.volume = box_volume(g.hull);
      break;
    case ShapeKind::Cylinder: {
      const bool disk = dim == 2 && b.axis == 2;
      g.hull = {2 * b.radius, 2 * b.radius, 2 * b.radius};
      if (!disk) g.hull[b.axis] = b.height;
      if (dim == 2) g.hull[2] = 1.0;
      g.volume = disk       ? pi * b.radius * b.radius
                 : dim == 2 ? 2 * b.radius * b.height
                            : pi * b.radius * b.radius * b.height;
      break;
    }
    case ShapeKind::Sphere:
      g.hull = {2 * b.radius, 2 * b.radius, dim == 2 ? 1.0 : 2 * b.radius};
      g.volume = dim == 2 ? pi * b.radius * b.radius : 4.0 / 3.0 * pi * std::pow(b.radius, 3);
      break;
    case ShapeKind::Mesh:
      g.hull = extents(b.mesh->lo, b.mesh->hi, dim);
      g.volume = dim == 3 ? std::min(mesh_volume(b.mesh->mesh), box_volume(g.hull)) : box_volume(g.hull);
      break;
  }
  return g;
}

std::string bytes_text(double b) {
  if (b >= 1024.0 * 1024 * 1024) return fmt::format("{:.1f} GiB", b / (1024.0 * 1024 * 1024));
  if (b >= 1024.0 * 1024) return fmt::format("{:.1f} MiB", b / (1024.0 * 1024));
  return fmt::format("{:.0f} KiB", b / 1024.0);
}

// Reads "Key:   123 kB" from a /proc file.
double proc_kib(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) {
      std::istringstream ss(line.substr(key.size() + 1));
      double kib = 0;
      ss >> kib;
      return kib * 1024.0;
    }
  return -1;
}

double read_number_file(const fs::path& p) {
  std::ifstream in(p);
  std::string s;
  if (!(in >> s) || s == "max") return -1;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    return -1;
  }
}

// The cgroup v2 folder of this process, from /proc/self/cgroup ("0::/path").
fs::path own_cgroup() {
  std::ifstream in("/proc/self/cgroup");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("0::", 0) == 0)
      return fs::path("/sys/fs/cgroup") / fs::path(line.substr(3)).relative_path();
  return {};
}

// The free space of the file system the folder will live on.
double free_disk_bytes(fs::path dir) {
  std::error_code ec;
  dir = fs::absolute(dir, ec);
  while (!dir.empty() && !fs::exists(dir, ec)) {
    if (dir == dir.parent_path()) break;
    dir = dir.parent_path();
  }
  struct statvfs st {};
  if (::statvfs(dir.c_str(), &st) != 0) return -1;
  return static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
}

}  // namespace

ParticleCounts estimate_particle_counts(const Scenario& sc) {
  const int dim = sc.dimension;
  const double l0 = sc.spacing;
  const double cell = std::pow(l0, dim);
  ParticleCounts c;
  for (const BodySpec& b : sc.bodies) {
    const BodyGeometry g = geometry_of(b, dim);
    if (b.role == BodyRole::Fluid) {
      c.fluid += g.volume / cell;
      continue;
    }
    const int layers = b.wall_layers + b.dummy_layers;
    const double t = layers * l0;
    // The faces that carry layers: a container's open faces and a solid's
    // faces across a periodic axis have none.
    unsigned faces = 0;
    for (int a = 0; a < dim; ++a)
      if (!sc.domain.periodic[a]) faces |= 3u << (2 * a);
    if (b.wall_form == WallForm::Container) faces &= ~b.open_faces;
    // The shell of `layers` particle layers: outside the box of a container,
    // inside the surface of a solid (at most the solid itself).
    const double shell =
        b.wall_form == WallForm::Container && b.shape == ShapeKind::Box
            ? offset_box_volume(g.hull, t, dim, faces) - box_volume(g.hull)
            : std::min(g.volume, box_volume(g.hull) - offset_box_volume(g.hull, -t, dim, faces));
    const double n = shell / cell;
    const double wall_share = layers > 0 ? double(b.wall_layers) / layers : 0.0;
    c.wall += n * wall_share;
    c.dummy += n * (1.0 - wall_share);
  }
  c.fluid += inlet_particles(sc);
  return c;
}

double inlet_particles(const Scenario& sc) {
  const int dim = sc.dimension;
  const double l0 = sc.spacing;
  double n = 0;
  for (const InletSpec& in : sc.inlets) {
    // Layers of the nozzle's exit emitted over the time it is open in the run.
    const double open = std::max(0.0, std::min(in.end_time, sc.end_time) - in.start_time);
    const double per_layer = static_cast<double>(exit_offsets(in.direction, in.diameter, l0, dim).size());
    n += per_layer * std::ceil(in.speed * open / l0);
  }
  return n;
}

MemoryLimit available_memory() {
  MemoryLimit m{proc_kib("/proc/meminfo", "MemAvailable"), "the memory available (MemAvailable)"};
  if (m.bytes < 0) m = {std::numeric_limits<double>::infinity(), "no limit known"};
  const fs::path cg = own_cgroup();
  if (!cg.empty()) {
    const double max = read_number_file(cg / "memory.max");
    const double current = read_number_file(cg / "memory.current");
    if (max > 0 && max - std::max(0.0, current) < m.bytes)
      m = {max - std::max(0.0, current), "the cgroup's memory.max"};
  }
  struct rlimit rl {};
  const double vm_size = proc_kib("/proc/self/status", "VmSize");
  if (::getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    const double left = static_cast<double>(rl.rlim_cur) - std::max(0.0, vm_size);
    if (left < m.bytes) m = {left, "the address-space limit (ulimit -v)"};
  }
  const double data = proc_kib("/proc/self/status", "VmData");
  if (::getrlimit(RLIMIT_DATA, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    const double left = static_cast<double>(rl.rlim_cur) - std::max(0.0, data);
    if (left < m.bytes) m = {left, "the data-segment limit (ulimit -d)"};
  }
  m.bytes = std::max(0.0, m.bytes);
  return m;
}

void check_resources(const Scenario& sc, const ResourceCheckOptions& opt) {
  const ParticleCounts counts = estimate_particle_counts(sc);
  const MemoryEstimate mem = estimate_memory(sc, counts);
  std::vector<std::string> problems;
  const MemoryLimit limit = available_memory();
  if (mem.total_bytes() > limit.bytes)
    problems.push_back(fmt::format(
        "the run would need about {} of memory ({:.3g} particles estimated from the geometry, about {:.0f} bytes "
        "each at the peak; `mpsoil check` prints the breakdown), more than the {} that {} leaves: make {} larger "
        "(the particle count falls as its {}) or the bodies smaller",
        bytes_text(mem.total_bytes()), counts.total(), mem.total_bytes() / std::max(1.0, counts.total()),
        bytes_text(limit.bytes), limit.source, opt.spacing_key, sc.dimension == 2 ? "square" : "cube"));
  if (!opt.out_dir.empty() && sc.frame_interval > 0) {
    const double frames = std::floor(sc.end_time / sc.frame_interval + 1e-9) + 1.0;
    const double disk = frames * mem.frame_bytes;
    const double free = free_disk_bytes(opt.out_dir);
    if (free >= 0 && disk > free)
      problems.push_back(fmt::format("its {:.0f} frames would take about {} on disk ({} each), more than the {} "
                                     "free where {} lies: make output.frame_interval longer, or choose another --out",
                                     frames, bytes_text(disk), bytes_text(mem.frame_bytes), bytes_text(free),
                                     opt.out_dir.string()));
  }
  if (problems.empty()) return;
  const std::string text = fmt::format("{}", fmt::join(problems, "; and "));
  if (opt.allow_large) {
    fmt::print(stderr, "warning: {} (--allow-large: running anyway)\n", text);
    return;
  }
  throw InputError(fmt::format("refused before the run: {}; or pass --allow-large to run anyway", text));
}

}  // namespace mpsoil::app
