#include "actor/belief/belief_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/actor/test_world_builder.h"

namespace qs {
namespace {

using testing::EmptyRoom;
using testing::MakeSolid;

double NaiveEntropy(double l) {
  const double p = 1.0 / (1.0 + std::exp(-l));
  return -p * std::log2(p) - (1 - p) * std::log2(1 - p);
}

TEST(BeliefMapTest, EntropyMatchesEquation27) {
  EXPECT_FLOAT_EQ(CellEntropyBits(0.0f), 1.0f);
  for (float l : {-8.0f, -3.0f, -2.0f, -0.5f, 0.3f, 1.0f, 2.0f, 6.0f}) {
    EXPECT_NEAR(CellEntropyBits(l), NaiveEntropy(l), 1e-6) << l;
    EXPECT_EQ(CellEntropyBits(l), CellEntropyBits(-l));
  }
  // p = sigmoid(-2) = 0.119203: H = 0.119203 * 3.06847 + 0.880797 * 0.183152 = 0.527065 bits.
  EXPECT_NEAR(CellEntropyBits(-2.0f), 0.527065, 1e-6);
  // Stays finite and positive where the naive form breaks down (p rounds to 0).
  EXPECT_GT(CellEntropyBits(-60.0f), 0.0f);
  EXPECT_LT(CellEntropyBits(-60.0f), 1e-20f);
}

TEST(BeliefMapTest, PriorIsOneBitEverywhere) {
  World w = EmptyRoom();
  BeliefMap b(w, BeliefConfig());
  EXPECT_EQ(b.nx(), 100);
  EXPECT_EQ(b.ny(), 100);
  EXPECT_EQ(b.num_observable(), 10000);
  EXPECT_DOUBLE_EQ(b.mean_entropy(), 1.0);
  EXPECT_DOUBLE_EQ(b.total_entropy(), 10000.0);
}

TEST(BeliefMapTest, BoxFootprintCellsAreUnobservable) {
  World w = EmptyRoom();
  // Axis-aligned 1 m x 0.6 m box centred at (3, 3): centres x in (2.5, 3.5), y in (2.7, 3.3).
  w.solids.push_back(MakeSolid(SolidKind::kBox, {3.0f, 3.0f, 0.5f}, {0.5f, 0.3f, 0.5f}));
  // A top blocker (hanging from the ceiling) does not hide the floor; a bottom one does.
  w.solids.push_back(MakeSolid(SolidKind::kBlocker, {7.0f, 7.0f, 2.25f}, {0.5f, 0.05f, 0.75f}));
  w.solids.push_back(MakeSolid(SolidKind::kBlocker, {7.0f, 2.0f, 0.75f}, {0.5f, 0.05f, 0.75f}));
  BeliefMap b(w, BeliefConfig());
  // Box: 10 columns (centres 2.55 .. 3.45) x 6 rows (2.75 .. 3.25) = 60 cells.
  // Bottom blocker at y = 2.0 +- 0.05: row with centre 1.95 and 2.05 both within -> 2 rows x 10.
  EXPECT_EQ(b.num_observable(), 10000 - 60 - 20);
  EXPECT_FALSE(b.observable(b.CellAt(3.0f, 3.0f)));
  EXPECT_TRUE(b.observable(b.CellAt(3.0f, 3.4f)));
  EXPECT_TRUE(b.observable(b.CellAt(7.0f, 7.0f)));
  EXPECT_FALSE(b.observable(b.CellAt(7.0f, 2.0f)));
}

TEST(BeliefMapTest, UpdateIsBayesInLogOddsAndReturnsMutualInformation) {
  World w = EmptyRoom();
  BeliefConfig cfg;
  cfg.set_l_occ(1.5f);
  cfg.set_l_emp(-2.0f);
  BeliefMap b(w, cfg);
  std::vector<CellObservation> obs = {{0, false}, {1, false}, {2, true}};
  const double expected = 3.0 - 2 * NaiveEntropy(-2.0) - NaiveEntropy(1.5);
  EXPECT_NEAR(b.InformationGain(obs), expected, 1e-6);
  EXPECT_DOUBLE_EQ(b.total_entropy(), 10000.0);  // InformationGain changes nothing
  EXPECT_NEAR(b.Update(obs), expected, 1e-6);
  EXPECT_FLOAT_EQ(b.log_odds(0), -2.0f);
  EXPECT_FLOAT_EQ(b.log_odds(2), 1.5f);
  EXPECT_NEAR(b.total_entropy(), 10000.0 - expected, 1e-6);
  // A second observation of the same cell adds its log-odds again (Eq. 2.3).
  const double second = b.Update({{0, false}});
  EXPECT_FLOAT_EQ(b.log_odds(0), -4.0f);
  EXPECT_NEAR(second, NaiveEntropy(-2.0) - NaiveEntropy(-4.0), 1e-6);
  // The incremental sum equals a recomputation from the cells.
  double sum = 0;
  for (int k = 0; k < b.num_cells(); ++k) sum += b.entropy()[k];
  EXPECT_NEAR(b.total_entropy(), sum, 1e-3);
  EXPECT_NEAR(b.mean_entropy(), sum / 10000.0, 1e-7);
}

TEST(BeliefMapTest, CellIndexing) {
  World w = EmptyRoom();
  BeliefMap b(w, BeliefConfig());
  EXPECT_EQ(b.CellAt(0.05f, 0.05f), 0);
  EXPECT_EQ(b.CellAt(0.15f, 0.05f), 1);
  EXPECT_EQ(b.CellAt(0.05f, 0.15f), 100);
  EXPECT_EQ(b.CellAt(9.95f, 9.95f), 9999);
  EXPECT_EQ(b.CellAt(-0.01f, 5.0f), -1);
  EXPECT_EQ(b.CellAt(10.0f, 5.0f), -1);
  EXPECT_EQ(b.CellAt(std::nanf(""), 5.0f), -1);
}

TEST(BeliefMapTest, RejectsBadConfig) {
  World w = EmptyRoom();
  BeliefConfig cfg;
  cfg.set_l_emp(0.5f);
  try {
    BeliefMap b(w, cfg);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("env.belief.l_emp"), std::string::npos);
  }
  cfg = BeliefConfig();
  cfg.set_cell_size(0.3f);  // 10 / 0.3 is not whole
  EXPECT_THROW(BeliefMap(w, cfg), std::exception);
}

}  // namespace
}  // namespace qs
