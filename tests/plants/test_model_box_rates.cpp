// Plant::box_rates of the car and the helicopter (their model templates instantiated with
// expr::IntervalScalar, docs/theory.md §12 "Reachable boxes"): the enclosures hold the double
// model's x' and e_n' at random points of random boxes, times and inputs; a box of zero width
// gives intervals a few ulps wide around the point value; where the model has no finite
// enclosure (tan's pole, g1 = 0) the answer is nullopt with the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "uchosma/expr/expression.hpp"
#include "uchosma/plants/car.hpp"
#include "uchosma/plants/helicopter.hpp"

namespace uchosma {
namespace {

using expr::Interval;

struct Ranges {
  std::vector<Interval> centre;  ///< where box centres are drawn
  std::vector<double> half;      ///< the largest half-width per state
};

std::vector<Interval> random_box(std::mt19937_64& rng, const Ranges& r) {
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  std::vector<Interval> box;
  box.reserve(r.centre.size());
  for (std::size_t j = 0; j < r.centre.size(); ++j) {
    const double c = r.centre[j].lo + (r.centre[j].hi - r.centre[j].lo) * frac(rng);
    const double h = r.half[j] * frac(rng);
    box.push_back({c - h, c + h});
  }
  return box;
}

bool inside(double v, const Interval& i) { return i.lo <= v && v <= i.hi; }

// For `boxes` random boxes (and t_hi, u_max), 30 random points of each (corners included in the
// draw by clamping a wider uniform): the double model's x' and the loop's e_n' lie in the
// enclosures. Returns the number of boxes with an enclosure.
int check_enclosures(const Plant& p, const Ranges& r, int boxes, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> frac(-0.1, 1.1);
  const int n = p.state_dim(), m = p.input_dim();
  const auto loops = p.loops();
  int enclosed = 0;
  for (int k = 0; k < boxes; ++k) {
    const std::vector<Interval> box = random_box(rng, r);
    const double t_hi = 5.0 * std::clamp(frac(rng), 0.0, 1.0), u_max = 10.0 * std::clamp(frac(rng), 0.0, 1.0);
    int offset = 0;
    for (int l = 0; l < static_cast<int>(loops.size()); ++l) {
      offset += loops[static_cast<std::size_t>(l)].order;
      std::string why;
      const std::optional<BoxRates> rates = p.box_rates(l, box, t_hi, u_max, &why);
      EXPECT_TRUE(rates) << why;  // the ranges keep clear of the model's singularities
      if (!rates) continue;
      ++enclosed;
      EXPECT_EQ(rates->dx.size(), static_cast<std::size_t>(n));
      for (int s = 0; s < 30; ++s) {
        auto at = [&](double lo, double hi) { return std::clamp(lo + (hi - lo) * std::clamp(frac(rng), 0.0, 1.0), lo, hi); };
        std::vector<double> x(static_cast<std::size_t>(n)), u(static_cast<std::size_t>(m)),
            dx(static_cast<std::size_t>(n)), de(static_cast<std::size_t>(p.chain_dim()));
        for (int j = 0; j < n; ++j) x[static_cast<std::size_t>(j)] = at(box[static_cast<std::size_t>(j)].lo, box[static_cast<std::size_t>(j)].hi);
        for (int j = 0; j < m; ++j) u[static_cast<std::size_t>(j)] = at(-u_max, u_max);
        const double t = at(0.0, t_hi);
        p.rhs(t, x.data(), u.data(), dx.data());
        p.chain_rate(t, x.data(), dx.data(), de.data());
        for (int j = 0; j < n; ++j)
          if (!inside(dx[static_cast<std::size_t>(j)], rates->dx[static_cast<std::size_t>(j)])) {
            ADD_FAILURE() << p.kind() << " x" << j + 1 << "' = " << dx[static_cast<std::size_t>(j)] << " outside ["
                          << rates->dx[static_cast<std::size_t>(j)].lo << ", " << rates->dx[static_cast<std::size_t>(j)].hi
                          << "]";
            return -1;
          }
        const double last = de[static_cast<std::size_t>(offset - 1)];
        if (!inside(last, rates->last_rate)) {
          ADD_FAILURE() << p.kind() << " loop " << l << " e_n' = " << last << " outside [" << rates->last_rate.lo
                        << ", " << rates->last_rate.hi << "]";
          return -1;
        }
      }
    }
  }
  return enclosed;
}

// (X, Y, ψ, θ): headings within ±0.9 rad of the x axis (the paper path's tangent is within
// ±0.47 rad of it, so A = cos ψ + G' sin ψ stays > 0) and steering within ±0.6 rad.
const Ranges kCarRanges{{{-30, 30}, {-10, 20}, {-0.7, 0.7}, {-0.5, 0.5}}, {3.0, 3.0, 0.2, 0.1}};

TEST(ModelBoxRates, CarEnclosesTheModelOnRandomBoxes) {
  for (const auto channel : {CarParams::DisturbanceChannel::chain, CarParams::DisturbanceChannel::steering_rate})
    for (const char* d : {"2 + 0.2*sin(t)", "2 + 0.2*sin(t) + 0.1*x4*cos(x3) - 0.01*x1"}) {
      CarParams params;
      params.disturbance_channel = channel;
      const CarPlant car(params, Expression(d, 4));
      EXPECT_EQ(check_enclosures(car, kCarRanges, 60, 21), 60) << d;
    }
}

TEST(ModelBoxRates, HelicopterEnclosesTheModelOnRandomBoxes) {
  const Ranges r{{{-1, 1}, {-2, 2}, {-1, 1}, {-2, 2}}, {0.3, 0.5, 0.3, 0.5}};
  for (const char* d : {"0", "0.5*sin(3*t) + 0.2*x2*x4"}) {
    HelicopterParams params;
    params.pitch_setpoint = 0.1;
    const HelicopterPlant heli(params, Expression(d, 4));
    EXPECT_EQ(check_enclosures(heli, r, 60, 22), 120) << d;  // both loops of every box
  }
}

// A box of zero width, t_hi = 0 and u_max = 0 (u = 0): intervals around the double model's point
// values, a few ulps of the terms' scale wide (the directed roundings and the 4-ulp widening of
// sin and cos; the dependency effect needs width).
TEST(ModelBoxRates, ADegenerateBoxGivesIntervalsAFewUlpsWide) {
  const CarPlant car(CarParams{}, Expression("2 + 0.2*sin(t)", 4));
  HelicopterParams hp;
  hp.yaw_setpoint = -0.2;
  const HelicopterPlant heli(hp, Expression("0.3", 4));
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  double worst = 0.0;
  for (const Plant* p : {static_cast<const Plant*>(&car), static_cast<const Plant*>(&heli)}) {
    for (int k = 0; k < 50; ++k) {
      const std::vector<Interval> point = random_box(rng, {p == &car ? kCarRanges.centre : std::vector<Interval>{{-1, 1}, {-2, 2}, {-1, 1}, {-2, 2}}, {0, 0, 0, 0}});
      std::vector<double> x, u(static_cast<std::size_t>(p->input_dim()), 0.0), dx(4), de(static_cast<std::size_t>(p->chain_dim()));
      x.reserve(4);
      for (const Interval& i : point) x.push_back(i.lo);
      p->rhs(0.0, x.data(), u.data(), dx.data());
      p->chain_rate(0.0, x.data(), dx.data(), de.data());
      int offset = 0;
      for (int l = 0; l < static_cast<int>(p->loops().size()); ++l) {
        offset += p->loops()[static_cast<std::size_t>(l)].order;
        std::string why;
        const std::optional<BoxRates> r = p->box_rates(l, point, 0.0, 0.0, &why);
        ASSERT_TRUE(r) << why;
        std::vector<std::pair<double, Interval>> pairs;
        pairs.reserve(5);
        for (int j = 0; j < 4; ++j) pairs.emplace_back(dx[static_cast<std::size_t>(j)], r->dx[static_cast<std::size_t>(j)]);
        pairs.emplace_back(de[static_cast<std::size_t>(offset - 1)], r->last_rate);
        for (const auto& [v, i] : pairs) {
          ASSERT_TRUE(inside(v, i)) << p->kind() << ": " << v << " outside [" << i.lo << ", " << i.hi << "]";
          // The scale of the terms: the car's e3' sums terms up to V³ |G'''| ~ 10, the
          // helicopter's x' terms up to |u| + |G/J_p| ~ 10.
          const double width = i.hi - i.lo, scale = 10.0 + std::abs(v);
          worst = std::max(worst, width / (scale * 0x1p-52));
          EXPECT_LE(width, 128 * 0x1p-52 * scale) << p->kind() << ": [" << i.lo << ", " << i.hi << "] around " << v;
        }
      }
    }
  }
  RecordProperty("worst_width_in_ulps_of_scale", std::to_string(worst));
  EXPECT_GT(worst, 0.0);  // the intervals are not collapsed to the double values
}

TEST(ModelBoxRates, NoEnclosureAtTheModelsSingularitiesSaysWhy) {
  const CarPlant car(CarParams{}, Expression("2 + 0.2*sin(t)", 4));
  std::string why;
  // θ across π/2: the pole of tan θ in ω.
  EXPECT_FALSE(car.box_rates(0, {{0, 1}, {0, 1}, {0, 0.1}, {1.5, 1.6}}, 1.0, 1.0, &why));
  EXPECT_NE(why.find("car"), std::string::npos) << why;
  EXPECT_NE(why.find("tan"), std::string::npos) << why;
  EXPECT_NE(why.find("x4 in [1.5, 1.6]"), std::string::npos) << why;
  // At X = 0, G' = a w = 0.5, so A = cos ψ + 0.5 sin ψ = 0 at ψ = π − atan 2 ≈ 2.034: g1 = 0 and
  // θ' = u + d / g1 has no enclosure.
  why.clear();
  EXPECT_FALSE(car.box_rates(0, {{0, 0}, {0, 1}, {1.9, 2.2}, {0, 0.1}}, 1.0, 1.0, &why));
  EXPECT_NE(why.find("g1"), std::string::npos) << why;
  EXPECT_NE(why.find("x3 in [1.9, 2.2]"), std::string::npos) << why;
  // The same box with the disturbance on the steering rate (θ' = u + d) has an enclosure.
  CarParams steering;
  steering.disturbance_channel = CarParams::DisturbanceChannel::steering_rate;
  EXPECT_TRUE(CarPlant(steering, Expression("2", 4)).box_rates(0, {{0, 0}, {0, 1}, {1.9, 2.2}, {0, 0.1}}, 1.0, 1.0, &why))
      << why;
  // Bad boxes and loops.
  EXPECT_FALSE(car.box_rates(1, {{0, 0}, {0, 0}, {0, 0}, {0, 0}}, 1.0, 1.0, &why));
  EXPECT_NE(why.find("no loop 1"), std::string::npos) << why;
  EXPECT_FALSE(car.box_rates(0, {{0, 0}, {0, 0}, {0, 0}}, 1.0, 1.0, &why));
  EXPECT_NE(why.find("3 rows for 4 states"), std::string::npos) << why;
  EXPECT_FALSE(car.box_rates(0, {{0, 0}, {1, 0}, {0, 0}, {0, 0}}, 1.0, 1.0, &why));
  EXPECT_NE(why.find("x2 row"), std::string::npos) << why;
  const HelicopterPlant heli(HelicopterParams{}, Expression("1/x1", 4));
  EXPECT_FALSE(heli.box_rates(0, {{-0.1, 0.1}, {0, 0}, {0, 0}, {0, 0}}, 1.0, 1.0, &why));
  EXPECT_NE(why.find("helicopter"), std::string::npos) << why;
  EXPECT_NE(why.find("disturbance"), std::string::npos) << why;
  EXPECT_FALSE(heli.box_rates(2, {{0.1, 0.2}, {0, 0}, {0, 0}, {0, 0}}, 1.0, std::nan(""), &why));
}

}  // namespace
}  // namespace uchosma
