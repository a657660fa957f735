#include "tandem/prediction/rest_places.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace tandem::prediction {
namespace {

TEST(RestPlaces, HomeIsTheMostVisitedPlaceOnceItHasEnoughVisits) {
  RestPlaces r;  // radius 0.10 m, rests of 0.3 s or more, home after 3 visits
  const Vec3 home(1.0, 0.2, 0.05), object(0.6, -0.3, 0.1);
  Vec3 h = Vec3::Zero();
  r.add_rest(home, 1.0);
  r.add_rest(object, 1.0);
  r.add_rest(home + Vec3(0.02, 0, 0), 0.5);
  EXPECT_FALSE(r.home(h));  // two visits only
  r.add_rest(home - Vec3(0.02, 0, 0.01), 0.8);
  ASSERT_TRUE(r.home(h));
  EXPECT_NEAR((h - (home - Vec3(0, 0, 0.01 / 3))).norm(), 0.0, 1e-12);  // mean of the visits
  EXPECT_EQ(r.places(), 2);
  for (int i = 0; i < 4; ++i) r.add_rest(object, 1.0);  // now the object is visited most
  ASSERT_TRUE(r.home(h));
  EXPECT_NEAR((h - object).norm(), 0.0, 1e-12);
  r.reset();
  EXPECT_FALSE(r.home(h));
  EXPECT_EQ(r.places(), 0);
}

TEST(RestPlaces, ShortPausesAndBadDataAreNotRests) {
  RestPlaces r;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 5; ++i) r.add_rest(Vec3(1, 0, 0), 0.2);  // shorter than min_rest
  r.add_rest(Vec3(nan, 0, 0), 1.0);
  r.add_rest(Vec3(1, 0, 0), nan);
  EXPECT_EQ(r.places(), 0);
}

TEST(RestPlaces, RejectsInvalidParameters) {
  RestPlaceParams p;
  p.radius = 0.0;
  EXPECT_THROW(RestPlaces{p}, ConfigError);
  p = RestPlaceParams{};
  p.min_visits = 0;
  EXPECT_THROW(RestPlaces{p}, ConfigError);
}

// Every place visited once: a new place must not replace the home candidate (slot 0).
TEST(RestPlaces, ANewPlaceNeverReplacesTheHome) {
  RestPlaceParams p;
  p.min_visits = 1;
  RestPlaces r(p);
  for (int k = 0; k < RestPlaces::kPlaces; ++k) r.add_rest(Vec3(k, 0, 0), 1.0);
  r.add_rest(Vec3(0, 5, 0), 1.0);
  Vec3 h = Vec3::Ones();
  ASSERT_TRUE(r.home(h));
  EXPECT_EQ(h, Vec3(0, 0, 0));
}

TEST(RestPlaces, ANewPlaceReplacesTheLeastVisitedWhenFull) {
  RestPlaces r;
  for (int i = 0; i < 3; ++i) r.add_rest(Vec3(0, 0, 0), 1.0);  // home, 3 visits
  for (int k = 1; k < RestPlaces::kPlaces; ++k)
    for (int i = 0; i < 2; ++i) r.add_rest(Vec3(k, 0, 0), 1.0);  // 2 visits each
  ASSERT_EQ(r.places(), RestPlaces::kPlaces);
  r.add_rest(Vec3(0, 5, 0), 1.0);  // a ninth place: replaces one with 2 visits, not home
  EXPECT_EQ(r.places(), RestPlaces::kPlaces);
  Vec3 h = Vec3::Zero();
  ASSERT_TRUE(r.home(h));
  EXPECT_EQ(h, Vec3(0, 0, 0));
}

}  // namespace
}  // namespace tandem::prediction
