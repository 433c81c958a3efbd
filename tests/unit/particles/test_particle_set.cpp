#include <gtest/gtest.h>

#include <numeric>

#include "particles/particle_set.hpp"

using namespace mpsoil;

TEST(ParticleSet, AddAndPermuteKeepFieldsTogether) {
  ParticleSet ps(3);
  for (int i = 0; i < 5; ++i)
    ps.add({double(i), 2.0 * i, 3.0 * i}, i % 2 ? ParticleRole::Wall : ParticleRole::Fluid, 0, 0);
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

TEST(ParticleSet, EraseFlaggedKeepsOrderAndIds) {
  ParticleSet ps(2);
  for (int i = 0; i < 6; ++i) ps.add({double(i), 0, 0}, ParticleRole::Fluid, std::uint16_t(i), 0);
  ps.pressure[4] = 7.0;
  const std::vector<unsigned char> remove = {1, 0, 0, 1, 0, 0};
  ps.erase_flagged(remove);
  ASSERT_EQ(ps.size(), 4u);
  EXPECT_DOUBLE_EQ(ps.x[2], 4.0);
  EXPECT_DOUBLE_EQ(ps.pressure[2], 7.0);
  EXPECT_EQ(ps.material[2], 4);
  const std::uint32_t kept[] = {1, 2, 4, 5};
  for (std::size_t i = 0; i < ps.size(); ++i) EXPECT_EQ(ps.id[i], kept[i]) << "an erase must not renumber";
  ps.renumber_ids();
  for (std::size_t i = 0; i < ps.size(); ++i) EXPECT_EQ(ps.id[i], i);
  ps.for_each_field([&](const auto& v) { EXPECT_EQ(v.size(), 4u); });
}
