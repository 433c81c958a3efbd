#pragma once
// Keeps the fluid on its side of every wall in the consistent scheme.
//
// Why: the consistent scheme has no particle collision step and no wall
// pressure; what keeps a fluid particle out of a wall is the divergence
// constraint of its own row, which holds for the particle's neighbourhood
// on average, not for each particle. A particle that hits a wall fast (a
// jet's front, a dam break's surge) can overshoot the wall surface by up to
// half a spacing within one step (measured: 0.48 l0 in the 2-D dam break,
// 0.96 l0 for the channel jet's front at 1 m/s, 5 mm), and in the next step
// the Morris extension through the wall no longer sees it in front of it.
//
// What it does: after the move, a fluid particle closer to a wall's surface
// than the guard distance g = l0/4 (the same floor that the wall factors of
// stokes_step.cpp put on a particle's distance) is put back to g along the
// surface normal, and its velocity into the wall, relative to the wall, is
// removed: an inelastic contact, which only takes energy out. A particle
// that keeps its distance is not touched, so a flow that stays clear of the
// walls is bit for bit the same with or without the guard.
#include <cstddef>
#include <span>

#include "core/vec.hpp"
#include "neighbors/neighbor_list.hpp"
#include "particles/particle_set.hpp"
#include "solver/consistent/wall_distance.hpp"

namespace mpsoil {

// Returns the number of particles put back. `nl`: the neighbour list of
// the step (before the move), whose wall neighbours name the walls each
// particle may have reached; `offsets`: each body's displacement after the move.
std::size_t guard_walls(ParticleSet& ps, const NeighborList& nl, const WallDistance& walls,
                        std::span<const Vec3> offsets, double spacing, int dimension);

}  // namespace mpsoil
