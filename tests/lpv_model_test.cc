// The LPV model built from the ROM database: exact at training winds,
// sparsity bookkeeping, the operating-point derivative, plant interpolation.
#include "core/lpv/lpv_model.h"

#include <gtest/gtest.h>

#include "core/lpv/plant_grid.h"
#include "tests/test_util.h"

namespace fowtccd {
namespace {

LinearModelSet NominalSet() {
  const StudyConfig& c = testing::DefaultConfig();
  const DesignModels d = BuildDesign(c, LoadRotorPerformance(c), 51.75, 12.5);
  return *DesignModelSet(d, "rom");
}

TEST(LpvModel, ReproducesEveryTrainingModelExactly) {
  const LinearModelSet set = NominalSet();
  const LpvModel lpv = LpvModel::Build(set);
  for (const LinearPoint& p : set.points) {
    const LinearPoint q = lpv.Evaluate(p.wind_mps);
    EXPECT_TRUE(q.A == p.A) << p.wind_mps;  // bit-identical at the nodes
    EXPECT_TRUE(q.B == p.B);
    EXPECT_TRUE(q.C == p.C);
    EXPECT_TRUE(q.D == p.D);
    EXPECT_TRUE(q.xop == p.xop);
    EXPECT_TRUE(q.uop == p.uop);
    EXPECT_TRUE(q.yop == p.yop);
  }
}

TEST(LpvModel, StructuralZerosStayZeroAndAreCounted) {
  const LpvModel lpv = LpvModel::Build(NominalSet());
  const SparsityReport& s = lpv.sparsity();
  EXPECT_EQ(s.entries, 25 + 15 + 50 + 30);
  EXPECT_LT(s.nonzero_union, s.entries);
  const LinearPoint q = lpv.Evaluate(12.3);
  EXPECT_EQ(q.A(kPitch, kGenSpeed), 0.0);  // kinematic row: only the rate
  EXPECT_EQ(q.A(kPitch, kPitchRate), 1.0);
  EXPECT_EQ(q.D(kOutTwrBsMxt, 1), 1.0);
}

// The counts follow the pattern: changing one entry at one or every wind
// moves nonzero_union / nonzero_all (and so mismatch) by exactly one.
TEST(LpvModel, SparsityCountsMoveWithOneEntry) {
  const LinearModelSet set = NominalSet();
  const SparsityReport s0 = LpvModel::Build(set).sparsity();
  ASSERT_GE(set.points.size(), 3u);
  // Nonzero at every wind (kinematic row) -> zero at one wind.
  LinearModelSet a = set;
  ASSERT_EQ(a.points[1].A(kPitch, kPitchRate), 1.0);
  a.points[1].A(kPitch, kPitchRate) = 0.0;
  const SparsityReport sa = LpvModel::Build(a).sparsity();
  EXPECT_EQ(sa.nonzero_union, s0.nonzero_union);
  EXPECT_EQ(sa.nonzero_all, s0.nonzero_all - 1);
  EXPECT_EQ(sa.mismatch(), s0.mismatch() + 1);
  // Structural zero -> nonzero at one wind.
  LinearModelSet b = set;
  for (const auto& p : b.points) ASSERT_EQ(p.A(kPitch, kGenSpeed), 0.0);
  b.points[1].A(kPitch, kGenSpeed) = 0.5;
  const SparsityReport sb = LpvModel::Build(b).sparsity();
  EXPECT_EQ(sb.nonzero_union, s0.nonzero_union + 1);
  EXPECT_EQ(sb.nonzero_all, s0.nonzero_all);
  EXPECT_EQ(sb.mismatch(), s0.mismatch() + 1);
  // Structural zero -> nonzero at every wind: no new mismatch.
  for (auto& p : b.points) p.A(kPitch, kGenSpeed) = 0.5;
  const SparsityReport sc = LpvModel::Build(b).sparsity();
  EXPECT_EQ(sc.nonzero_union, s0.nonzero_union + 1);
  EXPECT_EQ(sc.nonzero_all, s0.nonzero_all + 1);
  EXPECT_EQ(sc.mismatch(), s0.mismatch());
  EXPECT_EQ(sc.entries, s0.entries);
}

TEST(LpvModel, OperatingPointDerivativeMatchesDifferences) {
  const LpvModel lpv = LpvModel::Build(NominalSet());
  for (double w : {4.4, 9.7, 12.2, 19.1}) {
    Eigen::VectorXd d;
    lpv.Evaluate(w, &d);
    const double h = 1e-6;
    const Eigen::VectorXd fd =
        (lpv.Evaluate(w + h).xop - lpv.Evaluate(w - h).xop) / (2 * h);
    EXPECT_TRUE(d.isApprox(fd, 1e-6)) << w << "\n" << d << "\n" << fd;
  }
}

TEST(LpvModel, BatchEqualsPointwise) {
  const LpvModel lpv = LpvModel::Build(NominalSet());
  Eigen::VectorXd w = Eigen::VectorXd::LinSpaced(200, 2.0, 26.0);
  LpvBatch batch;
  lpv.EvaluateBatch(w, &batch);
  LinearPoint u;
  for (int k = 0; k < w.size(); k += 17) {
    lpv.Unpack(batch, k, &u);
    Eigen::VectorXd d;
    const LinearPoint p = lpv.Evaluate(w(k), &d);
    EXPECT_TRUE(u.A == p.A && u.B == p.B && u.C == p.C && u.D == p.D);
    EXPECT_TRUE(u.xop == p.xop && u.yop == p.yop);
    EXPECT_TRUE(batch.dxop_dw.col(k) == d);
  }
}

TEST(LpvModel, RejectsMismatchedStructure) {
  LinearModelSet set = NominalSet();
  set.points[4].C.conservativeResize(9, 5);
  EXPECT_TRUE(testing::ThrowsWith([&] { LpvModel::Build(set); },
                                  "model at 7 m/s: C is 9 x 5, expected 10 x 5"));
  LinearModelSet one = NominalSet();
  one.points.resize(1);
  EXPECT_TRUE(testing::ThrowsWith([&] { LpvModel::Build(one); }, "two or more"));
}

TEST(PlantGrid, ReproducesGridNodesAndInterpolatesBetween) {
  StudyConfig c = testing::DefaultConfig();
  c.linearization.wind_speeds_mps = {6, 12, 18};
  const ModelDatabase db = BuildModelDatabase(c, LoadRotorPerformance(c), {2});
  const PlantGridModels grid = PlantGridModels::FromDatabase(db, "rom");
  // At a node both methods give the node's models exactly.
  const auto& node = grid.Node(3, 3);
  ASSERT_TRUE(node.has_value());
  for (auto m : {PlantInterpolation::kLinear, PlantInterpolation::kCubic}) {
    const LinearModelSet at = grid.At(57.0, 15.0, m);
    for (size_t k = 0; k < at.points.size(); ++k) {
      EXPECT_LE((at.points[k].A - node->points[k].A).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LE((at.points[k].xop - node->points[k].xop).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
  // Between nodes: close to the ROM linearized there directly.
  const DesignModels truth = BuildDesign(c, LoadRotorPerformance(c), 60.5, 16.5);
  for (auto m : {PlantInterpolation::kLinear, PlantInterpolation::kCubic}) {
    const LinearModelSet at = grid.At(60.5, 16.5, m);
    for (size_t k = 0; k < at.points.size(); ++k) {
      const double scale = truth.models[k].A.cwiseAbs().maxCoeff();
      EXPECT_LE((at.points[k].A - truth.models[k].A).cwiseAbs().maxCoeff(),
                0.02 * scale);
    }
  }
  EXPECT_TRUE(testing::ThrowsWith(
      [&] { grid.At(37.0, 7.0, PlantInterpolation::kLinear); }, "infeasible"));
  EXPECT_TRUE(testing::ThrowsWith(
      [&] { grid.At(80.0, 12.0, PlantInterpolation::kLinear); },
      "outside the plant grid"));
}

}  // namespace
}  // namespace fowtccd
