#pragma once
// Prescribed motion of rigid walls: a constant velocity, or a table of
// velocities in time (BodySpec::motion), linear between rows and held at the
// first row's value before it and at the last row's after it. Positions
// follow the exact integral of that velocity, so a wall lands where the
// table says whatever the step sizes are.
#include <vector>

#include "core/vec.hpp"
#include "particles/particle_set.hpp"
#include "scenario/scenario.hpp"

namespace mpsoil {

// Velocity of a body at time t [s]; zero for fluid bodies and fixed walls.
Vec3 body_velocity(const BodySpec& body, double t);

// Displacement of a body from t0 to t1 [m]: the integral of body_velocity.
Vec3 body_displacement(const BodySpec& body, double t0, double t1);

// Gives every wall and dummy particle its body's velocity at time t.
void set_wall_velocities(const Scenario& sc, ParticleSet& ps, double t);

// Moves the moving walls from t to t + dt, gives their particles the
// velocity at t + dt and adds the step's displacement to `displacement`
// (per body).
void advance_moving_walls(const Scenario& sc, ParticleSet& ps, double t, double dt,
                          std::vector<Vec3>& displacement);

}  // namespace mpsoil
