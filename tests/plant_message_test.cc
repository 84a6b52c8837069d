// The plant message and assignment of the MPI pool (apps/mpi/plant_message.h):
// a round trip keeps every field bit for bit, and damaged bytes are refused.
#include "apps/mpi/plant_message.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace fowtccd {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

PlantMessage Sample() {
  PlantMessage m;
  m.index = (1ull << 40) + 3;
  m.record.key = {51.750000000000007, 0.1 + 0.2, 6, 0.78539816339744828};
  m.record.design_feasible = true;
  m.record.reason = "";
  for (int c = 1; c <= 3; ++c) {
    SolveRecord s;
    s.wind_case = c;
    s.wind_mean_mps = 2.0 + 2 * c;
    s.status = c == 2 ? OcpStatus::kInfeasible : OcpStatus::kOptimal;
    s.avg_power_W = c == 2 ? std::nan("") : 1.0 / 3.0 * 1e7 * c;
    s.objective = -s.avg_power_W;
    s.iterations = 17 * c;
    s.solve_time_s = 1e-300 * c;
    s.replay_verdict = c == 2 ? "none" : c == 1 ? "consistent" : "drifted";
    s.replay_avg_power_W = c == 2 ? std::nan("") : s.avg_power_W * (1 + 1e-3 * c) + 1e-9;
    s.power_ceiling_W = 1.0 / 7.0 * 1e8 * c;
    m.record.solves.push_back(s);
  }
  m.record.elapsed_s = 2.5;
  m.summary = {61234.56789, 4914.59742969134, 118.25552946115182, 1};
  m.evaluate_s = 2.75;
  return m;
}

TEST(PlantMessage, RoundTripIsBitExact) {
  const PlantMessage a = Sample();
  const PlantMessage b = UnpackPlantMessage(PackPlantMessage(a));
  EXPECT_EQ(b.index, a.index);
  EXPECT_TRUE(SameBits(b.record.key.cs_m, a.record.key.cs_m));
  EXPECT_TRUE(SameBits(b.record.key.cd_m, a.record.key.cd_m));
  EXPECT_TRUE(SameBits(b.record.key.theta_max_deg, a.record.key.theta_max_deg));
  EXPECT_TRUE(SameBits(b.record.key.omega_max_radps, a.record.key.omega_max_radps));
  EXPECT_EQ(b.record.design_feasible, a.record.design_feasible);
  ASSERT_EQ(b.record.solves.size(), a.record.solves.size());
  for (size_t k = 0; k < a.record.solves.size(); ++k) {
    const SolveRecord &x = a.record.solves[k], &y = b.record.solves[k];
    EXPECT_EQ(y.wind_case, x.wind_case);
    EXPECT_EQ(y.status, x.status);
    EXPECT_EQ(y.iterations, x.iterations);
    EXPECT_TRUE(SameBits(y.wind_mean_mps, x.wind_mean_mps));
    EXPECT_TRUE(SameBits(y.avg_power_W, x.avg_power_W)) << k;  // NaN too
    EXPECT_TRUE(SameBits(y.objective, x.objective));
    EXPECT_TRUE(SameBits(y.solve_time_s, x.solve_time_s));
    EXPECT_EQ(y.replay_verdict, x.replay_verdict);
    EXPECT_TRUE(SameBits(y.replay_avg_power_W, x.replay_avg_power_W)) << k;  // NaN too
    EXPECT_TRUE(SameBits(y.power_ceiling_W, x.power_ceiling_W));
  }
  EXPECT_TRUE(SameBits(b.record.elapsed_s, a.record.elapsed_s));
  EXPECT_TRUE(SameBits(b.summary.aep_MWh, a.summary.aep_MWh));
  EXPECT_TRUE(SameBits(b.summary.capex_per_kW, a.summary.capex_per_kW));
  EXPECT_TRUE(SameBits(b.summary.lcoe_per_MWh, a.summary.lcoe_per_MWh));
  EXPECT_EQ(b.summary.infeasible_cases, a.summary.infeasible_cases);
  EXPECT_TRUE(SameBits(b.evaluate_s, a.evaluate_s));
}

TEST(PlantMessage, InfeasibleDesignKeepsItsReasonAndInfiniteLcoe) {
  PlantMessage a;
  a.index = 7;
  a.record.key = {36, 6, 6, 0.785};
  a.record.design_feasible = false;
  a.record.reason = "statically_unstable: GM < 0, with a comma, and \xc3\xa9";
  a.summary.lcoe_per_MWh = std::numeric_limits<double>::infinity();
  const PlantMessage b = UnpackPlantMessage(PackPlantMessage(a));
  EXPECT_FALSE(b.record.design_feasible);
  EXPECT_EQ(b.record.reason, a.record.reason);
  EXPECT_TRUE(b.record.solves.empty());
  EXPECT_TRUE(std::isinf(b.summary.lcoe_per_MWh));
}

TEST(PlantMessage, DamagedBytesAreRefused) {
  const std::string bytes = PackPlantMessage(Sample());
  for (size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_THROW(UnpackPlantMessage(bytes.substr(0, n)), std::runtime_error) << n;
  }
  EXPECT_THROW(UnpackPlantMessage(bytes + "x"), std::runtime_error);
  std::string wrong = bytes;
  wrong[0] ^= 1;
  EXPECT_THROW(UnpackPlantMessage(wrong), std::runtime_error);
}

// The assignment rank 0 sends with a plant: index and key bit for bit;
// truncated, extended or foreign bytes (a plant message among them) refused.
TEST(PlantAssignment, RoundTripIsBitExactAndDamageIsRefused) {
  const PlantAssignment a{(1ull << 41) + 5, {51.750000000000007, 0.1 + 0.2, 4, 0.78539816339744828}};
  const std::string bytes = PackPlantAssignment(a);
  const PlantAssignment b = UnpackPlantAssignment(bytes);
  EXPECT_EQ(b.index, a.index);
  EXPECT_TRUE(SameBits(b.key.cs_m, a.key.cs_m));
  EXPECT_TRUE(SameBits(b.key.cd_m, a.key.cd_m));
  EXPECT_TRUE(SameBits(b.key.theta_max_deg, a.key.theta_max_deg));
  EXPECT_TRUE(SameBits(b.key.omega_max_radps, a.key.omega_max_radps));
  for (size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_THROW(UnpackPlantAssignment(bytes.substr(0, n)), std::runtime_error) << n;
  }
  EXPECT_THROW(UnpackPlantAssignment(bytes + "x"), std::runtime_error);
  EXPECT_THROW(UnpackPlantAssignment(PackPlantMessage(Sample())), std::runtime_error);
  EXPECT_THROW(UnpackPlantMessage(bytes), std::runtime_error);
}

}  // namespace
}  // namespace fowtccd
