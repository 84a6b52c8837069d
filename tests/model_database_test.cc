// The linear-model database: build, statuses, exact JSON round trip, and
// the reader's error messages.
#include "core/linear/model_database.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/test_util.h"

namespace fowtccd {
namespace {

StudyConfig SmallConfig() {
  StudyConfig c = testing::DefaultConfig();
  c.plant_grid.column_spacing_m = {36.0, 60.0, 2};
  c.plant_grid.column_diameter_m = {6.0, 15.0, 2};
  c.linearization.wind_speeds_mps = {5.0, 11.0, 20.0};
  return c;
}

const ModelDatabase& Small() {
  static const ModelDatabase db = [] {
    const StudyConfig c = SmallConfig();
    return BuildModelDatabase(c, LoadRotorPerformance(c), {2});
  }();
  return db;
}

TEST(ModelDatabase, BuildsGridWithStatuses) {
  const ModelDatabase& db = Small();
  ASSERT_EQ(db.designs.size(), 4u);
  // (36, 6) has no static pitch stability (FACTS table): kept, no models.
  const DesignModels& bad = db.Design(0, 0);
  EXPECT_EQ(bad.status, DesignStatus::kStaticallyUnstable);
  EXPECT_TRUE(bad.models.empty());
  EXPECT_NE(bad.reason.find("C55"), std::string::npos);
  const DesignModels& good = db.Design(1, 1);
  EXPECT_EQ(good.status, DesignStatus::kOk);
  ASSERT_EQ(good.models.size(), 3u);
  EXPECT_DOUBLE_EQ(good.models[1].wind_mps, 11.0);
  EXPECT_DOUBLE_EQ(good.column_spacing_m, 60.0);
  EXPECT_EQ(db.CountModels(),
            3 * static_cast<int>(std::count_if(
                    db.designs.begin(), db.designs.end(),
                    [](const auto& d) { return d.status == DesignStatus::kOk; })));
}

TEST(ModelDatabase, ParallelBuildEqualsSerialBuild) {
  const StudyConfig c = SmallConfig();
  const ModelDatabase serial = BuildModelDatabase(c, LoadRotorPerformance(c), {1});
  EXPECT_EQ(ModelDatabaseToJson(serial), ModelDatabaseToJson(Small()));
}

TEST(ModelDatabase, JsonRoundTripIsExact) {
  const ModelDatabase& db = Small();
  const std::string text = ModelDatabaseToJson(db);
  const ModelDatabase back = ModelDatabaseFromJson(text, "mem.json");
  ASSERT_EQ(back.designs.size(), db.designs.size());
  for (size_t k = 0; k < db.designs.size(); ++k) {
    const DesignModels& a = db.designs[k];
    const DesignModels& b = back.designs[k];
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.reason, b.reason);
    EXPECT_EQ(a.platform.pitch_stiffness_Nmprad, b.platform.pitch_stiffness_Nmprad);
    ASSERT_EQ(a.models.size(), b.models.size());
    for (size_t i = 0; i < a.models.size(); ++i) {
      EXPECT_TRUE(a.models[i].A == b.models[i].A);  // bit-identical
      EXPECT_TRUE(a.models[i].B == b.models[i].B);
      EXPECT_TRUE(a.models[i].C == b.models[i].C);
      EXPECT_TRUE(a.models[i].D == b.models[i].D);
      EXPECT_TRUE(a.models[i].xop == b.models[i].xop);
      EXPECT_TRUE(a.models[i].uop == b.models[i].uop);
      EXPECT_TRUE(a.models[i].yop == b.models[i].yop);
      EXPECT_EQ(a.models[i].region, b.models[i].region);
    }
  }
  EXPECT_EQ(ModelDatabaseToJson(back), text);
  // And through a file.
  const std::string path = testing::TempDir("db") + "/linear_models.json";
  testing::WriteFile(path, text);
  EXPECT_EQ(ModelDatabaseToJson(ReadModelDatabase(path)), text);
}

TEST(ModelDatabase, ReaderErrorsNameTheField) {
  using nlohmann::json;
  const json good = json::parse(ModelDatabaseToJson(Small()));
  auto with = [&](auto edit) {
    json j = good;
    edit(j);
    return j.dump();
  };
  EXPECT_TRUE(testing::ThrowsWith(
      [&] { ModelDatabaseFromJson("{not json", "x.json"); },
      "x.json: not valid JSON at byte"));
  EXPECT_TRUE(testing::ThrowsWith(
      [&] {
        ModelDatabaseFromJson(with([](json& j) { j["version"] = 2; }), "x.json");
      },
      "x.json: version: this fowtccd reads version 1"));
  EXPECT_TRUE(testing::ThrowsWith(
      [&] {
        ModelDatabaseFromJson(
            with([](json& j) { j["designs"][3]["models"][1]["A"][2].erase(0); }),
            "x.json");
      },
      "designs[3].models[1].A[2]: expected 5 columns"));
  EXPECT_TRUE(testing::ThrowsWith(
      [&] {
        ModelDatabaseFromJson(
            with([](json& j) { j["designs"][3]["models"][0].erase("yop"); }),
            "x.json");
      },
      "designs[3].models[0]: missing 'yop'"));
  EXPECT_TRUE(testing::ThrowsWith(
      [&] {
        ModelDatabaseFromJson(with([](json& j) { j["states"][4] = "rotor"; }),
                              "x.json");
      },
      "states[4]: expected 'gen_speed_radps'"));
  EXPECT_TRUE(testing::ThrowsWith(
      [&] {
        ModelDatabaseFromJson(
            with([](json& j) { j["designs"][1]["models"][0]["xop"][1] = "x"; }),
            "x.json");
      },
      "designs[1].models[0].xop[1]: expected a number"));
  EXPECT_TRUE(testing::ThrowsWith(
      [] { ReadModelDatabase("/nonexistent/db.json"); }, "cannot open"));
}

}  // namespace
}  // namespace fowtccd
