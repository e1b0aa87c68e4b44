// The distribution's wire format and chunking (lib/src/sim/distribution.hpp, docs/cluster.md):
// a slot read back equals the result written, field by field and bit for bit (NaN, ±inf, −0,
// empty and present optionals, a trajectory); an error comes back with its type and message;
// the chunks of any batch cover every job once, shrink, and give every rank work when there is enough.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sim/distribution.hpp"
#include "uchosma/controllers/registry.hpp"
#include "uchosma/plants/plant.hpp"
#include "uchosma/sim/cluster.hpp"

namespace uchosma::sim_detail {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

bool same_rows(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i], b[i])) return false;
  return true;
}

SimResult round_trip(const SimResult& r, std::exception_ptr error = nullptr, std::exception_ptr* back = nullptr) {
  std::string bytes;
  append_slot(bytes, r, error);
  bytes.push_back('#');  // a following slot's first byte: read_slot must stop before it
  const char* p = bytes.data();
  SimResult out;
  std::exception_ptr e;
  read_slot(p, bytes.data() + bytes.size(), &out, &e);
  EXPECT_EQ(p, bytes.data() + bytes.size() - 1) << "read_slot read more or less than append_slot wrote";
  if (back) *back = e;
  return out;
}

TEST(DistributionWire, ResultComesBackBitForBit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  SimResult r;
  r.status = SimStatus::work_limit;
  r.engine = SimEngine::vector_lanes;
  r.settling_time = std::nullopt;
  r.entered_at = -0.0;
  r.t_end = 3.25;
  r.steps = 1234567890123LL;
  r.peak_u = inf;
  r.total_variation = nan;
  r.integral_u2 = 1e-300;
  r.itae = std::nextafter(1.0, 2.0);
  r.sup_sigma_after_settling = -inf;
  r.disturbance_error_after_settling = 5e-324;
  r.lumped_rate = LumpedRatePeak{8.0, -0.0, {nan, 1e300}};
  StateBounds sb;
  sb.late_from = 7.5;
  sb.sup_early = {1.0, nan};
  sb.sup_late = {-0.0, 2.5};
  sb.reached_late = true;
  sb.min = {-inf, -1.0};
  sb.max = {inf, 5e-324};
  r.state_bounds = sb;
  r.message = std::string("step budget\0spent", 17);
  Trajectory t;
  t.t = {0.0, 0.5, 1.0};
  t.e = {{1.0, 2.0}, {nan, -0.0}, {}};
  t.x = {{3.0}};
  t.u = {};
  t.sigma = {{nan}};
  t.disturbance = {{0.1, 0.2, 0.3}};
  t.disturbance_estimate = {{-0.1}};
  r.trajectory = t;

  const SimResult b = round_trip(r);
  EXPECT_EQ(b.status, r.status);
  EXPECT_EQ(b.engine, r.engine);
  EXPECT_FALSE(b.settling_time.has_value());
  ASSERT_TRUE(b.entered_at.has_value());
  EXPECT_TRUE(same_bits(*b.entered_at, -0.0));
  for (auto [x, y] : {std::pair{b.t_end, r.t_end}, {b.peak_u, r.peak_u}, {b.total_variation, r.total_variation},
                      {b.integral_u2, r.integral_u2}, {b.itae, r.itae},
                      {b.sup_sigma_after_settling, r.sup_sigma_after_settling},
                      {b.disturbance_error_after_settling, r.disturbance_error_after_settling}})
    EXPECT_TRUE(same_bits(x, y)) << x << " vs " << y;
  EXPECT_EQ(b.steps, r.steps);
  ASSERT_TRUE(b.lumped_rate.has_value());
  EXPECT_TRUE(same_bits(b.lumped_rate->value, 8.0));
  EXPECT_TRUE(same_bits(b.lumped_rate->t, -0.0));
  EXPECT_TRUE(same_bits(b.lumped_rate->x, r.lumped_rate->x));
  ASSERT_TRUE(b.state_bounds.has_value());
  EXPECT_TRUE(same_bits(b.state_bounds->late_from, 7.5));
  EXPECT_TRUE(same_bits(b.state_bounds->sup_early, sb.sup_early));
  EXPECT_TRUE(same_bits(b.state_bounds->sup_late, sb.sup_late));
  EXPECT_TRUE(b.state_bounds->reached_late);
  EXPECT_TRUE(same_bits(b.state_bounds->min, sb.min));
  EXPECT_TRUE(same_bits(b.state_bounds->max, sb.max));
  EXPECT_EQ(b.message, r.message);
  ASSERT_TRUE(b.trajectory.has_value());
  EXPECT_TRUE(same_bits(b.trajectory->t, t.t));
  EXPECT_TRUE(same_rows(b.trajectory->e, t.e));
  EXPECT_TRUE(same_rows(b.trajectory->x, t.x));
  EXPECT_TRUE(same_rows(b.trajectory->u, t.u));
  EXPECT_TRUE(same_rows(b.trajectory->sigma, t.sigma));
  EXPECT_TRUE(same_rows(b.trajectory->disturbance, t.disturbance));
  EXPECT_TRUE(same_rows(b.trajectory->disturbance_estimate, t.disturbance_estimate));

  SimResult s;  // settled, no trajectory
  s.status = SimStatus::settled;
  s.settling_time = 1.5;
  const SimResult c = round_trip(s);
  EXPECT_EQ(c.status, SimStatus::settled);
  ASSERT_TRUE(c.settling_time.has_value());
  EXPECT_EQ(*c.settling_time, 1.5);
  EXPECT_FALSE(c.entered_at.has_value());
  EXPECT_FALSE(c.lumped_rate.has_value());
  EXPECT_FALSE(c.state_bounds.has_value());
  EXPECT_FALSE(c.trajectory.has_value());
}

template <class E>
void expect_error_type(std::exception_ptr sent, const char* what) {
  std::exception_ptr back;
  round_trip(SimResult{}, sent, &back);
  ASSERT_TRUE(back);
  try {
    std::rethrow_exception(back);
  } catch (const E& e) {
    EXPECT_STREQ(e.what(), what);
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "came back as another type: " << e.what();
  }
}

TEST(DistributionWire, ErrorsComeBackWithTheirTypeAndMessage) {
  expect_error_type<PlantDomainError>(std::make_exception_ptr(PlantDomainError("heading out of range")),
                                      "heading out of range");
  expect_error_type<ControllerSpecError>(std::make_exception_ptr(ControllerSpecError("k", "too short")),
                                         "k: too short");
  expect_error_type<std::invalid_argument>(std::make_exception_ptr(std::invalid_argument("bad ic")), "bad ic");
  expect_error_type<std::domain_error>(std::make_exception_ptr(std::domain_error("dom")), "dom");
  expect_error_type<std::runtime_error>(std::make_exception_ptr(std::logic_error("other")), "other");
  // a plain std::domain_error must not come back as a PlantDomainError
  std::exception_ptr back;
  round_trip(SimResult{}, std::make_exception_ptr(std::domain_error("plain")), &back);
  bool plant = false, domain = false;
  try {
    std::rethrow_exception(back);
  } catch (const PlantDomainError&) {
    plant = true;
  } catch (const std::domain_error&) {
    domain = true;
  }
  EXPECT_FALSE(plant);
  EXPECT_TRUE(domain);
}

TEST(DistributionWire, TruncatedBytesAreAnErrorNotARead) {
  SimResult r;
  r.message = "diverged at t = 1";
  std::string bytes;
  append_slot(bytes, r, nullptr);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    const char* p = bytes.data();
    SimResult out;
    std::exception_ptr e;
    EXPECT_THROW(read_slot(p, bytes.data() + cut, &out, &e), std::runtime_error) << "cut at " << cut;
  }
}

// A corrupt count whose byte size wraps (2^61 doubles = 2^64 bytes = 0) must be an error, not a
// read or an allocation of 2^61 doubles: every 8-byte window of a slot is overwritten with it.
TEST(DistributionWire, ACountWhoseByteSizeWrapsIsAnErrorNotAnAllocation) {
  SimResult r;
  r.message = "diverged at t = 1";
  std::string bytes;
  append_slot(bytes, r, nullptr);
  const std::uint64_t huge = std::uint64_t{1} << 61;
  for (std::size_t at = 0; at + sizeof(huge) <= bytes.size(); ++at) {
    std::string corrupt = bytes;
    std::memcpy(corrupt.data() + at, &huge, sizeof(huge));
    const char* p = corrupt.data();
    SimResult out;
    std::exception_ptr e;
    try {
      read_slot(p, corrupt.data() + corrupt.size(), &out, &e);
    } catch (const std::runtime_error&) {
      // the expected refusal
    } catch (const std::exception& other) {
      ADD_FAILURE() << "at byte " << at << ": " << other.what();
    }
  }
}

TEST(DistributionChunks, CoverEveryJobOnceShrinkAndGiveEveryRankWork) {
  for (int ranks : {1, 2, 3, 64, 1024})
    for (std::size_t n : {0u, 1u, 2u, 5u, 9u, 24u, 100u, 4096u, 1000000u}) {
      const std::size_t grain = batch_grain(n, ranks);
      const std::vector<std::size_t> b = chunk_bounds(n, ranks, grain);
      ASSERT_EQ(b.front(), 0u);
      ASSERT_EQ(b.back(), n);  // [b_k, b_k+1) for every k covers [0, n) once:
      for (std::size_t k = 1; k < b.size(); ++k) ASSERT_LT(b[k - 1], b[k]) << "an empty chunk";
      const std::size_t p = static_cast<std::size_t>(ranks);
      const std::size_t chunks = b.size() - 1;
      for (std::size_t k = 2; k < b.size(); ++k)
        EXPECT_LE(b[k] - b[k - 1], b[k - 1] - b[k - 2]) << "chunks grow at " << k;
      if (n >= p) {
        EXPECT_GE(chunks, p) << "a rank without work: n " << n << " ranks " << ranks;
      }
      if (n >= 8 * p) {
        EXPECT_EQ(grain, 8u);
        for (std::size_t k = 1; k + 1 < b.size(); ++k) EXPECT_GE(b[k] - b[k - 1], 8u) << "a partial vector";
        EXPECT_EQ(b[1], std::max<std::size_t>(8, (n + 2 * p - 1) / (2 * p))) << "the first chunk: half an even share";
      }
    }
  EXPECT_EQ(chunk_bounds(9, 3, batch_grain(9, 3)), (std::vector<std::size_t>{0, 3, 6, 9}));
  EXPECT_EQ(chunk_bounds(5, 1, batch_grain(5, 1)), (std::vector<std::size_t>{0, 5}));
  // grain 1 (distributed_for on one thread): 7 tasks on 3 ranks, ⌈7/6⌉ = 2 then single tasks
  EXPECT_EQ(chunk_bounds(7, 3, 1), (std::vector<std::size_t>{0, 2, 3, 4, 5, 6, 7}));
  // a rank asking for more than the guided share gets it, never more than what is left
  EXPECT_EQ(guided_chunk(100, 3, 40), 40u);
  EXPECT_EQ(guided_chunk(10, 3, 40), 10u);
  EXPECT_EQ(guided_chunk(600, 3, 1), 100u);
}

TEST(DistributedFor, AloneIsParallelForWithTheLowestIndexErrorAfterEveryIndexRan) {
  struct Slot {
    int value;
    double twice;
  };
  std::vector<Slot> slots(50, Slot{-1, 0.0});
  try {
    cluster::distributed_for(slots, 3, [&](std::size_t i) {
      slots[i] = Slot{static_cast<int>(i), 2.0 * static_cast<double>(i)};
      if (i == 17 || i == 31) throw std::invalid_argument("index " + std::to_string(i));
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "index 17");
  }
  for (std::size_t i = 0; i < slots.size(); ++i) {
    EXPECT_EQ(slots[i].value, static_cast<int>(i));
    EXPECT_EQ(slots[i].twice, 2.0 * static_cast<double>(i));
  }
}

}  // namespace
}  // namespace uchosma::sim_detail
