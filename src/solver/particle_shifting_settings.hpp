#pragma once
// The settings of particle shifting (solver/particle_shifting.hpp), which
// both schemes use: the classic scheme reads them from [shifting], the
// consistent one from [consistent].

namespace mpsoil {

struct ShiftingSettings {
  bool enabled{};
  double coefficient{};  // D / l0^2 per step
  double max_shift{};    // absolute [m] (the schema's value is in l0)
};

}  // namespace mpsoil
