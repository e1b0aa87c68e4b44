// Contract suite: every plant in plant_registry() is checked the moment it is registered.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "uchosma/plants/registry.hpp"

namespace uchosma {
namespace {

using ::testing::HasSubstr;

class PlantContract : public ::testing::TestWithParam<std::string> {
 protected:
  const PlantKindInfo& info() const { return *find_plant_kind(GetParam()); }
  std::shared_ptr<const Plant> plant() const { return info().make(info().example()); }

  /// Deterministic chain states, times and chain inputs in modest ranges.
  struct Sample {
    double t;
    std::vector<double> e, v;
  };
  std::vector<Sample> samples(const Plant& p, int count = 25) const {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    std::vector<Sample> out;
    for (int k = 0; k < count; ++k) {
      Sample s;
      s.t = 2.0 + 2.0 * U(rng);
      for (int i = 0; i < p.chain_dim(); ++i) s.e.push_back(U(rng));
      for (int l = 0; l < static_cast<int>(p.loops().size()); ++l) s.v.push_back(3.0 * U(rng));
      out.push_back(std::move(s));
    }
    return out;
  }

  /// Central difference of e along the flow dx at (t, x): (e(t+h, x+h dx) − e(t−h, x−h dx)) / 2h.
  static std::vector<double> fd_chain_rate(const Plant& p, double t, const std::vector<double>& x,
                                           const std::vector<double>& dx, double h = 1e-5) {
    std::vector<double> xp(x), xm(x), ep(p.chain_dim()), em(p.chain_dim()), r(p.chain_dim());
    for (std::size_t i = 0; i < x.size(); ++i) {
      xp[i] += h * dx[i];
      xm[i] -= h * dx[i];
    }
    p.chain_from_state(t + h, xp.data(), ep.data());
    p.chain_from_state(t - h, xm.data(), em.data());
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = (ep[i] - em[i]) / (2 * h);
    return r;
  }

  /// State x, input u and flow dx for a sample, through the plant's own maps.
  struct Flow {
    std::vector<double> x, u, dx;
  };
  static Flow flow(const Plant& p, const Sample& s) {
    Flow f{std::vector<double>(p.state_dim()), std::vector<double>(p.input_dim()),
           std::vector<double>(p.state_dim())};
    p.state_from_chain(s.t, s.e.data(), f.x.data());
    p.actuator_from_chain(s.t, f.x.data(), s.v.data(), f.u.data());
    p.rhs(s.t, f.x.data(), f.u.data(), f.dx.data());
    return f;
  }
};

TEST_P(PlantContract, ShapeIsConsistent) {
  const auto p = plant();
  EXPECT_EQ(p->kind(), GetParam());
  int total = 0;
  for (const LoopInfo& l : p->loops()) {
    EXPECT_GE(l.order, 1);
    EXPECT_FALSE(l.name.empty());
    total += l.order;
  }
  EXPECT_EQ(p->chain_dim(), total);
  EXPECT_GE(p->state_dim(), p->chain_dim());
  EXPECT_GE(p->input_dim(), 1);
  EXPECT_FALSE(p->describe().empty());
  EXPECT_FALSE(info().description.empty());
}

TEST_P(PlantContract, ChainStateRoundTrip) {
  const auto p = plant();
  for (const Sample& s : samples(*p)) {
    std::vector<double> x(p->state_dim()), e(p->chain_dim());
    p->state_from_chain(s.t, s.e.data(), x.data());
    p->chain_from_state(s.t, x.data(), e.data());
    for (int i = 0; i < p->chain_dim(); ++i) EXPECT_NEAR(e[i], s.e[i], 1e-10) << "i=" << i;
  }
}

TEST_P(PlantContract, OutputsAreFinite) {
  const auto p = plant();
  for (const Sample& s : samples(*p)) {
    const Flow f = flow(*p, s);
    for (double v : f.x) EXPECT_TRUE(std::isfinite(v));
    for (double v : f.u) EXPECT_TRUE(std::isfinite(v));
    for (double v : f.dx) EXPECT_TRUE(std::isfinite(v));
    std::vector<double> F(p->loops().size());
    p->lumped_disturbance(s.t, f.x.data(), s.v.data(), F.data());
    for (double v : F) EXPECT_TRUE(std::isfinite(v));
  }
}

TEST_P(PlantContract, ChainRateMatchesFiniteDifferences) {
  const auto p = plant();
  for (const Sample& s : samples(*p)) {
    const Flow f = flow(*p, s);
    std::vector<double> de(p->chain_dim());
    p->chain_rate(s.t, f.x.data(), f.dx.data(), de.data());
    const auto fd = fd_chain_rate(*p, s.t, f.x, f.dx);
    for (int i = 0; i < p->chain_dim(); ++i)
      EXPECT_NEAR(de[i], fd[i], 1e-6 * (1 + std::abs(fd[i]))) << "i=" << i << " t=" << s.t;
  }
}

// Inside a loop e_i' = e_{i+1}: the coordinates really form chains of integrators.
TEST_P(PlantContract, LoopsAreChainsOfIntegrators) {
  const auto p = plant();
  for (const Sample& s : samples(*p)) {
    const Flow f = flow(*p, s);
    std::vector<double> de(p->chain_dim());
    p->chain_rate(s.t, f.x.data(), f.dx.data(), de.data());
    int offset = 0;
    for (const LoopInfo& l : p->loops()) {
      for (int i = 0; i + 1 < l.order; ++i)
        EXPECT_NEAR(de[offset + i], s.e[offset + i + 1], 1e-9 * (1 + std::abs(s.e[offset + i + 1])))
            << l.name << " i=" << i;
      offset += l.order;
    }
  }
}

// F_l = e_{n_l}' − v_l, checked against a finite difference of e along the true flow.
TEST_P(PlantContract, LumpedDisturbanceIsLastChainRateMinusInput) {
  const auto p = plant();
  for (const Sample& s : samples(*p)) {
    const Flow f = flow(*p, s);
    std::vector<double> F(p->loops().size()), F_default(p->loops().size());
    p->lumped_disturbance(s.t, f.x.data(), s.v.data(), F.data());
    p->Plant::lumped_disturbance(s.t, f.x.data(), s.v.data(), F_default.data());
    const auto fd = fd_chain_rate(*p, s.t, f.x, f.dx);
    int offset = 0;
    for (std::size_t l = 0; l < F.size(); ++l) {
      offset += p->loops()[l].order;
      const double expected = fd[offset - 1] - s.v[l];
      EXPECT_NEAR(F[l], expected, 1e-6 * (1 + std::abs(fd[offset - 1]))) << "loop " << l;
      EXPECT_NEAR(F[l], F_default[l], 1e-10 * (1 + std::abs(F[l]))) << "loop " << l;
    }
  }
}

TEST_P(PlantContract, UnknownKeyIsSpecError) {
  PlantSpec s = info().example();
  s.params["no_such_key"] = 1.0;
  try {
    info().make(s);
    ADD_FAILURE() << "no error";
  } catch (const PlantSpecError& e) {
    EXPECT_EQ(e.section(), "plant");
    EXPECT_EQ(e.key(), "no_such_key");
    EXPECT_THAT(e.what(), HasSubstr("unknown key"));
  }
}

// Every listed key rejects a value of the wrong type (a list) with an error naming that key.
TEST_P(PlantContract, EveryKeyRejectsWrongType) {
  for (const PlantParameterInfo& param : info().parameters) {
    PlantSpec s = info().example();
    s.params[param.key] = std::vector<double>{1.0, 2.0};
    try {
      info().make(s);
      ADD_FAILURE() << param.key << ": no error";
    } catch (const PlantSpecError& e) {
      EXPECT_EQ(e.key(), param.key);
      EXPECT_THAT(e.what(), HasSubstr("expected a"));
    }
  }
}

TEST_P(PlantContract, BadDisturbanceIsSpecError) {
  PlantSpec s = info().example();
  s.disturbance = "2 + q";
  try {
    info().make(s);
    ADD_FAILURE() << "no error";
  } catch (const PlantSpecError& e) {
    EXPECT_EQ(e.section(), "disturbance");
    EXPECT_THAT(e.what(), HasSubstr("'q'"));
  }
}

TEST_P(PlantContract, MakePlantDispatchesOnKind) {
  const auto p = make_plant(info().example());
  EXPECT_EQ(p->kind(), GetParam());
}

std::vector<std::string> registered_kinds() {
  std::vector<std::string> kinds;
  for (const PlantKindInfo& info : plant_registry()) kinds.push_back(info.kind);
  return kinds;
}

INSTANTIATE_TEST_SUITE_P(AllPlants, PlantContract, ::testing::ValuesIn(registered_kinds()),
                         [](const auto& info) { return info.param; });

TEST(PlantRegistry, ListsThePapersPlants) {
  EXPECT_EQ(registered_kinds(),
            (std::vector<std::string>{"chain", "state_space", "robot_arm", "car", "helicopter"}));
}

}  // namespace
}  // namespace uchosma
