// The surface team (Sec. 7.4): where it puts the agents, what it refuses, and that it is a pure
// function of the readings it is fed.
#include <gtest/gtest.h>

#include "swarm/field/field.hpp"
#include "swarm/surface/team.hpp"

namespace swarm::surface {
namespace {

scenario::SurfaceCurveSpec spec() {
  scenario::SurfaceCurveSpec s;
  s.level = 20;
  s.level_gain = 0.2;
  s.mu = 2;
  return s;
}

TEST(SurfaceTeam, StartsInTheFig38LayoutAboutTheCentreInTheWorldAxes) {
  const Vec3 c(4.3, 0, 0);
  const SurfaceTeam team(spec(), 6, c, field::NoiseSpec{});
  const auto layout = fig38_layout(6, spec().side, spec().normal_offset, true);
  ASSERT_TRUE(layout.has_value());
  ASSERT_EQ(team.formation().size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR((team.formation()[i] - (c + (*layout)[i])).norm(), 0.0, 1e-15);
  EXPECT_EQ(team.k(), 0u);
}

TEST(SurfaceTeam, RefusesSevenSymmetricAgentsAndReadingsOfTheWrongCount) {
  EXPECT_THROW(SurfaceTeam(spec(), 7, Vec3::Zero(), field::NoiseSpec{}), std::invalid_argument);
  EXPECT_THROW(SurfaceTeam(spec(), 5, Vec3::Zero(), field::NoiseSpec{}), std::invalid_argument);
  SurfaceTeam team(spec(), 6, Vec3(4.3, 0, 0), field::NoiseSpec{});
  EXPECT_THROW(team.step(VecX::Zero(5)), std::invalid_argument);
}

TEST(SurfaceTeam, TwoTeamsFedTheSameReadingsStayIdenticalAndFollowTheLevel) {
  // What lets every agent process keep the same formation: the team is a function of the
  // readings alone. Exact readings of the cylinder z = 20 (x^2 + y^2) / 4.5^2.
  field::FieldSpec fs;
  fs.kind = field::FieldKind::cylinder3d;
  fs.center = Vec3::Zero();
  fs.radius = 4.5;
  fs.level = 20;
  const auto f = field::make_field(fs);
  SurfaceTeam a(spec(), 6, Vec3(4.3, 0, 0), field::NoiseSpec{}), b(spec(), 6, Vec3(4.3, 0, 0), field::NoiseSpec{});
  for (int k = 0; k < 200; ++k) {
    VecX y(6);
    for (int i = 0; i < 6; ++i) y[i] = f->value(a.formation()[static_cast<std::size_t>(i)]);
    a.step(y);
    b.step(y);
    ASSERT_EQ(a.formation(), b.formation()) << "step " << k;
  }
  // Without noise the centre reaches the level surface (the cylinder of radius 4.5).
  EXPECT_NEAR(f->value(a.last().centre), 20.0, 0.5);
  EXPECT_EQ(a.k(), 200u);
}

}  // namespace
}  // namespace swarm::surface
