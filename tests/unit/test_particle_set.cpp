#include <gtest/gtest.h>

#include <numeric>

#include "particles/particle_set.hpp"

using namespace mpsoil;

TEST(ParticleSet, AddAndPermuteKeepFieldsTogether) {
  ParticleSet ps(3);
  for (int i = 0; i < 5; ++i) ps.add({double(i), 2.0 * i, 3.0 * i}, i % 2 ? ParticleRole::Wall : ParticleRole::Fluid, 0, 0);
  std::vector<std::uint32_t> order = {4, 3, 2, 1, 0};
  ps.permute(order);
  for (std::size_t k = 0; k < ps.size(); ++k) {
    const double old = 4.0 - double(k);
    EXPECT_EQ(ps.id[k], std::uint32_t(old));
    EXPECT_DOUBLE_EQ(ps.x[k], old);
    EXPECT_DOUBLE_EQ(ps.z[k], 3.0 * old);
    EXPECT_EQ(ps.role[k], int(old) % 2 ? ParticleRole::Wall : ParticleRole::Fluid);
  }
  EXPECT_EQ(ps.count(ParticleRole::Wall), 2u);
}

TEST(ParticleSet, TwoDimensionalIgnoresZ) {
  ParticleSet ps(2);
  ps.add({1, 2, 3}, ParticleRole::Fluid, 0, 0);
  EXPECT_EQ(ps.z[0], 0.0);
  EXPECT_THROW(ParticleSet(4), std::invalid_argument);
}
