#include "simulation/body_motion.hpp"

#include <algorithm>

namespace mpsoil {

namespace {

Vec3 lerp(const VelocityKnot& a, const VelocityKnot& b, double t) {
  const double s = (t - a.time) / (b.time - a.time);
  return a.velocity + s * (b.velocity - a.velocity);
}

// Integral of the table's velocity from the first row's time to t
// (negative for t before it): trapezoids over the rows passed.
Vec3 table_integral(const std::vector<VelocityKnot>& m, double t) {
  if (t <= m.front().time) return (t - m.front().time) * m.front().velocity;
  Vec3 sum{0, 0, 0};
  for (std::size_t k = 0; k + 1 < m.size(); ++k) {
    const VelocityKnot& a = m[k];
    const VelocityKnot& b = m[k + 1];
    if (t <= b.time) return sum + (0.5 * (t - a.time)) * (a.velocity + lerp(a, b, t));
    sum = sum + (0.5 * (b.time - a.time)) * (a.velocity + b.velocity);
  }
  return sum + (t - m.back().time) * m.back().velocity;
}

}  // namespace

Vec3 body_velocity(const BodySpec& body, double t) {
  if (body.role != BodyRole::MovingWall) return {0, 0, 0};
  const auto& m = body.motion;
  if (m.empty()) return body.velocity;
  if (t <= m.front().time) return m.front().velocity;
  if (t >= m.back().time) return m.back().velocity;
  // The first row strictly after t; the loader guarantees increasing times.
  const auto next =
      std::upper_bound(m.begin(), m.end(), t, [](double x, const VelocityKnot& k) { return x < k.time; });
  return lerp(*(next - 1), *next, t);
}

Vec3 body_displacement(const BodySpec& body, double t0, double t1) {
  if (body.role != BodyRole::MovingWall) return {0, 0, 0};
  if (body.motion.empty()) return (t1 - t0) * body.velocity;
  return table_integral(body.motion, t1) - table_integral(body.motion, t0);
}

void set_wall_velocities(const Scenario& sc, ParticleSet& ps, double t) {
  std::vector<Vec3> v(sc.bodies.size());
  for (std::size_t b = 0; b < sc.bodies.size(); ++b) v[b] = body_velocity(sc.bodies[b], t);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] == ParticleRole::Fluid) continue;
    const Vec3& u = v[ps.body[i]];
    ps.vx[i] = u[0];
    ps.vy[i] = u[1];
    ps.vz[i] = u[2];
  }
}

void advance_moving_walls(const Scenario& sc, ParticleSet& ps, double t, double dt,
                          std::vector<Vec3>& displacement) {
  std::vector<Vec3> step(sc.bodies.size(), Vec3{0, 0, 0});
  std::vector<Vec3> v_end(sc.bodies.size(), Vec3{0, 0, 0});
  for (std::size_t b = 0; b < sc.bodies.size(); ++b) {
    if (sc.bodies[b].role != BodyRole::MovingWall) continue;
    step[b] = body_displacement(sc.bodies[b], t, t + dt);
    v_end[b] = body_velocity(sc.bodies[b], t + dt);
    displacement[b] = displacement[b] + step[b];
  }
  const bool three_d = sc.dimension == 3;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.role[i] == ParticleRole::Fluid) continue;
    const std::size_t b = ps.body[i];
    if (sc.bodies[b].role != BodyRole::MovingWall) continue;
    ps.x[i] += step[b][0];
    ps.y[i] += step[b][1];
    if (three_d) ps.z[i] += step[b][2];
    ps.vx[i] = v_end[b][0];
    ps.vy[i] = v_end[b][1];
    ps.vz[i] = v_end[b][2];
  }
}

}  // namespace mpsoil
