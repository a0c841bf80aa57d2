#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "swarm/field/field.hpp"

namespace swarm::field {
namespace {

std::unique_ptr<Field> make(const std::string& kind) { return make_field(default_field_spec(*parse_field_kind(kind))); }

TEST(Field, BowlIsTheThesisQuadratic) {
  const auto f = make("bowl");
  for (const Vec3& r : {Vec3(0, 0, 0), Vec3(3, 12, 0), Vec3(10, 10, 0), Vec3(-4.5, 7.25, 0)}) {
    const double expected = std::pow(r.x() - 10, 2) + 2 * std::pow(r.y() - 10, 2);
    EXPECT_DOUBLE_EQ(f->value(r), expected) << r.transpose();
  }
  EXPECT_EQ(f->dims(), 2);
  EXPECT_EQ(f->kind(), "bowl");
  ASSERT_EQ(f->minima().size(), 1u);
  EXPECT_TRUE(f->minima()[0].position.isApprox(Vec3(10, 10, 0)));
  EXPECT_DOUBLE_EQ(f->z_min(), 0.0);
}

TEST(Field, BowlTakesCenterWeightsAndOffset) {
  FieldSpec s;
  s.center = Vec3(1, -2, 0);
  s.weights = Vec3(3, 0.5, 0);
  s.offset = 4;
  const auto f = make_field(s);
  EXPECT_DOUBLE_EQ(f->value(Vec3(2, 0, 0)), 3 * 1 + 0.5 * 4 + 4);
  EXPECT_DOUBLE_EQ(f->z_min(), 4.0);
}

TEST(Field, TwoDimensionalFieldsIgnoreTheThirdCoordinate) {
  for (const char* kind : {"bowl", "light", "plume"}) {
    const auto f = make(kind);
    EXPECT_DOUBLE_EQ(f->value(Vec3(3, 4, 0)), f->value(Vec3(3, 4, 17))) << kind;
    EXPECT_DOUBLE_EQ(f->gradient(Vec3(3, 4, 5)).z(), 0.0) << kind;
    EXPECT_DOUBLE_EQ(f->distance_to_minimum(Vec3(3, 4, 0)), f->distance_to_minimum(Vec3(3, 4, 9))) << kind;
  }
}

TEST(Field, LightReadsZeroUnderTheBulbAndApproachesTheMaximumFarAway) {
  const auto f = make("light");
  const FieldSpec s = default_field_spec(FieldKind::light);
  EXPECT_DOUBLE_EQ(f->value(s.light_source), 0.0);
  EXPECT_NEAR(f->value(s.light_source + Vec3(1000, 0, 0)), 5000.0, 0.01);
  // Lower is brighter: readings rise monotonically with the distance to the bulb.
  double previous = -1;
  for (double d = 0; d < 3.0; d += 0.05) {
    const double v = f->value(s.light_source + Vec3(d * 0.6, d * 0.8, 0));
    EXPECT_GT(v, previous);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 5000.0);
    previous = v;
  }
  EXPECT_EQ(f->reading_range(), std::make_pair(0.0, 5000.0));
  EXPECT_TRUE(f->minima()[0].position.isApprox(s.light_source));
  EXPECT_DOUBLE_EQ(f->z_min(), 0.0);
}

TEST(Field, LightFallsOffAsTheInverseSquareOfTheDistanceToTheBulb) {
  FieldSpec s = default_field_spec(FieldKind::light);
  s.scale = 0.3;
  const auto f = make_field(s);
  const double d = 0.7;
  const double brightness = 1.0 / (1.0 + d * d / (0.3 * 0.3));
  EXPECT_NEAR(f->value(s.light_source + Vec3(d, 0, 0)), 5000.0 * (1.0 - brightness), 1e-9);
}

TEST(Field, PlumeHasItsMinimaAtTheSources) {
  FieldSpec s = default_field_spec(FieldKind::plume);
  s.base = 50;
  s.sources = {{Vec3(0, 0, 0), 30, 1.0}, {Vec3(8, 3, 0), 45, 1.5}};
  const auto f = make_field(s);
  const auto minima = f->minima();
  ASSERT_EQ(minima.size(), 2u);
  EXPECT_NEAR((minima[0].position - Vec3(0, 0, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((minima[1].position - Vec3(8, 3, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(minima[0].value, 50 - 30, 1e-4);  // the other plume's tail adds ~4e-6
  EXPECT_NEAR(f->z_min(), 50 - 45, 1e-4);
  EXPECT_NEAR(f->value(Vec3(100, 100, 0)), 50.0, 1e-9);
  EXPECT_NEAR(f->distance_to_minimum(Vec3(7, 3, 0)), 1.0, 1e-6);
}

TEST(Field, PlumeMinimaAreTheLocalMinimaWhenPlumesOverlap) {
  FieldSpec s = default_field_spec(FieldKind::plume);
  s.sources = {{Vec3(0, 0, 0), 10, 1.0}, {Vec3(1.5, 0, 0), 10, 1.0}};
  const auto f = make_field(s);
  for (const auto& m : f->minima()) {
    EXPECT_LT(f->gradient(m.position).norm(), 1e-6);
    EXPECT_DOUBLE_EQ(m.value, f->value(m.position));
  }
}

TEST(Field, CylinderHasTheLevelSurfaceOfTheThesisAtRadiusFourPointFive) {
  const auto f = make("cylinder3d");
  EXPECT_EQ(f->dims(), 3);
  EXPECT_DOUBLE_EQ(f->value(Vec3(4.5, 0, 0)), 20.0);
  EXPECT_DOUBLE_EQ(f->value(Vec3(0, -4.5, 3)), 20.0);
  EXPECT_LT(f->value(Vec3(4.3, 0, 0)), 20.0);  // the thesis's start, 0.2 inside
  EXPECT_DOUBLE_EQ(f->value(Vec3(1, 2, 0)), f->value(Vec3(1, 2, 50)));
  // Minimum set: the z axis.
  EXPECT_DOUBLE_EQ(f->z_min(), 0.0);
  EXPECT_DOUBLE_EQ(f->distance_to_minimum(Vec3(3, 4, -20)), 5.0);
}

TEST(Field, EllipsoidHasTheLevelSurfaceThroughItsSemiAxes) {
  const auto f = make("ellipsoid3d");
  EXPECT_EQ(f->dims(), 3);
  EXPECT_DOUBLE_EQ(f->value(Vec3(4.5, 0, 0)), 20.0);
  EXPECT_DOUBLE_EQ(f->value(Vec3(0, 3, 0)), 20.0);
  EXPECT_DOUBLE_EQ(f->value(Vec3(0, 0, -2)), 20.0);
  ASSERT_EQ(f->minima().size(), 1u);
  EXPECT_TRUE(f->minima()[0].position.isApprox(Vec3::Zero()));
  EXPECT_DOUBLE_EQ(f->distance_to_minimum(Vec3(0, 3, 4)), 5.0);
}

class EveryFieldKind : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryFieldKind, GradientMatchesFiniteDifferences) {
  const auto f = make(GetParam());
  const Vec3 c = f->minima()[0].position;
  const double h = 1e-5;
  for (const Vec3& offset : {Vec3(0.3, -0.2, 0.1), Vec3(1.1, 0.7, -0.4), Vec3(-2.0, 1.3, 0.9), Vec3(0.05, 0.02, 0.3)}) {
    const Vec3 r = c + offset;
    Vec3 fd = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = Vec3::Unit(k) * h;
      fd[k] = (f->value(r + e) - f->value(r - e)) / (2 * h);
    }
    const Vec3 g = f->gradient(r);
    EXPECT_LT((g - fd).norm(), 1e-5 * std::max(1.0, g.norm())) << GetParam() << " at " << r.transpose();
  }
}

TEST_P(EveryFieldKind, NoPointNearTheMinimumIsLower) {
  const auto f = make(GetParam());
  for (const auto& m : f->minima()) {
    EXPECT_DOUBLE_EQ(f->value(m.position), m.value);
    EXPECT_LT(f->gradient(m.position).norm(), 1e-9);
    for (int i = 0; i < 24; ++i) {
      const double a = i * 3.14159265358979 / 12;
      const Vec3 d(std::cos(a), std::sin(a), f->dims() == 3 ? 0.5 * std::sin(2 * a) : 0.0);
      EXPECT_GE(f->value(m.position + 0.1 * d), m.value) << GetParam();
    }
    EXPECT_DOUBLE_EQ(f->distance_to_minimum(m.position), 0.0);
  }
  EXPECT_EQ(f->kind(), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Field, EveryFieldKind, ::testing::ValuesIn(field_kinds()),
                         [](const auto& info) { return info.param; });

TEST(Field, EveryKindsNameReadsBackToItsKindAndNoOtherNameReads) {
  ASSERT_EQ(field_kinds().size(), 5u);
  for (std::size_t i = 0; i < field_kinds().size(); ++i) {
    const std::optional<FieldKind> k = parse_field_kind(field_kinds()[i]);
    ASSERT_TRUE(k.has_value()) << field_kinds()[i];
    EXPECT_EQ(static_cast<std::size_t>(*k), i);
    EXPECT_EQ(to_string(*k), field_kinds()[i]);
    EXPECT_EQ(make_field(default_field_spec(*k))->dims(), dims_of(*k)) << field_kinds()[i];
  }
  EXPECT_FALSE(parse_field_kind("saddle").has_value());
  EXPECT_FALSE(parse_field_kind("").has_value());
}

TEST(Field, MakeFieldRejectsNonPositiveShapes) {
  FieldSpec light = default_field_spec(FieldKind::light);
  light.scale = 0;
  EXPECT_THROW((void)make_field(light), std::invalid_argument);
  FieldSpec plume = default_field_spec(FieldKind::plume);
  plume.sources.clear();
  EXPECT_THROW((void)make_field(plume), std::invalid_argument);
  FieldSpec cyl = default_field_spec(FieldKind::cylinder3d);
  cyl.radius = -1;
  EXPECT_THROW((void)make_field(cyl), std::invalid_argument);
  FieldSpec ell = default_field_spec(FieldKind::ellipsoid3d);
  ell.semi_axes = Vec3(1, 0, 1);
  EXPECT_THROW((void)make_field(ell), std::invalid_argument);
}

}  // namespace
}  // namespace swarm::field
