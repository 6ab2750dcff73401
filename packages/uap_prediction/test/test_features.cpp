// Frame transforms, history / social-grid / map encoding and dataset building on in-memory scenes.
#include "scene.hpp"
#include "uap_prediction/dataset.hpp"
#include "uap_prediction/features.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace uap::prediction {
namespace {

TEST(AgentFrame, RoundTripsPointsAndRotatesCovariances) {
  AgentFrame f{core::Vec2(10.0, -3.0), 0.7};
  for (const core::Vec2& p : {core::Vec2(0, 0), core::Vec2(12.5, 4.0), core::Vec2(-100, 33)}) {
    const core::Vec2 back = f.to_world(f.to_local(p));
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-12);
  }
  // A point straight ahead of the heading is on the local +x axis.
  const core::Vec2 ahead = f.origin + 5.0 * core::Vec2(std::cos(0.7), std::sin(0.7));
  EXPECT_NEAR(f.to_local(ahead).x(), 5.0, 1e-12);
  EXPECT_NEAR(f.to_local(ahead).y(), 0.0, 1e-12);
  // Variance along the local x axis becomes variance along the heading in the world.
  core::Mat2 local;
  local << 4.0, 0.0, 0.0, 1.0;
  const core::Mat2 w = f.cov_to_world(local);
  const core::Vec2 h(std::cos(0.7), std::sin(0.7));
  EXPECT_NEAR(h.dot(w * h), 4.0, 1e-12);
  EXPECT_NEAR(w.determinant(), 4.0, 1e-12);
}

TEST(EncodeAgent, ShapesMasksAndImputationOfAShortHistory) {
  const scenario::Scenario s = test::straight_road(4, 80);
  FeatureConfig cfg;
  const auto obs = observe_recorded(s, 9, cfg.history_steps);  // only 10 recorded points
  ASSERT_EQ(obs.size(), 4U);
  const AgentFeatures f = encode_agent(obs, 0, MapSegments::from_scenario(s), cfg);
  ASSERT_EQ(f.history.size(), static_cast<std::size_t>(cfg.history_steps * 3));
  ASSERT_EQ(f.map.size(), static_cast<std::size_t>(cfg.map_px * cfg.map_px));
  int valid = 0;
  for (int i = 0; i < cfg.history_steps; ++i) valid += f.history[static_cast<std::size_t>(3 * i + 2)] > 0.5F ? 1 : 0;
  EXPECT_EQ(valid, 10);
  // Missing early points repeat the earliest observed one; the current point is the origin.
  EXPECT_FLOAT_EQ(f.history[0], f.history[3 * 20]);
  EXPECT_NEAR(f.history[3 * 29], 0.0, 1e-6);
  EXPECT_LT(f.history[3 * 20], 0.0F);  // the car came from behind (it drives forward)
  EXPECT_EQ(f.neighbour_histories.size(), f.neighbour_cells.size() * static_cast<std::size_t>(cfg.history_steps * 3));
}

TEST(EncodeAgent, KinematicHistoryIsTheFiniteDifferencesOfThePositions) {
  // A target accelerating uniformly along heading 0.6 rad: x(t) = v0 t + a t^2 / 2 along it, so in
  // its own frame the backward difference of velocity is v0 + a (t - dt / 2) and of acceleration a.
  FeatureConfig cfg;
  cfg.kinematics = true;
  ASSERT_EQ(cfg.history_channels(), 7);
  const int H = cfg.history_steps, now = 40, gap = now - 10;  // step `gap` is not observed
  const double yaw = 0.6, v0 = 4.0, acc = 1.5, dt = 0.1;
  core::ObservedObstacle o;
  o.id = 7;
  for (int k = now - H + 1; k <= now; ++k) {
    core::ObservedSample smp;
    smp.step = k;
    smp.observed = k != gap;
    const double t = k * dt, along = v0 * t + 0.5 * acc * t * t;
    smp.state.x = 5.0 + along * std::cos(yaw);
    smp.state.y = -2.0 + along * std::sin(yaw);
    smp.state.yaw = yaw;
    o.history.push_back(smp);
  }
  const AgentFeatures f = encode_agent({o}, 0, MapSegments{}, cfg);
  ASSERT_EQ(f.history.size(), static_cast<std::size_t>(H * 7));
  const double scale = cfg.position_scale_m;
  for (int i = 0; i < H; ++i) {
    const int k = now - H + 1 + i;
    const float* r = f.history.data() + static_cast<std::ptrdiff_t>(7 * i);
    SCOPED_TRACE("step " + std::to_string(k));
    EXPECT_EQ(r[6], k == gap ? 0.0F : 1.0F);
    const bool has_v = i >= 1 && k != gap && k - 1 != gap;
    const bool has_a = has_v && i >= 2 && k - 2 != gap;
    const double v = has_v ? (v0 + acc * (k * dt - dt / 2)) / scale : 0.0;
    EXPECT_NEAR(r[2], v, 2e-4);   // along the heading = the frame's x axis
    EXPECT_NEAR(r[3], 0.0, 2e-4);
    EXPECT_NEAR(r[4], has_a ? acc / scale : 0.0, 5e-3);
    EXPECT_NEAR(r[5], 0.0, 5e-3);
  }
  // The positions are the default layout's, channel for channel.
  FeatureConfig plain = cfg;
  plain.kinematics = false;
  const AgentFeatures g = encode_agent({o}, 0, MapSegments{}, plain);
  for (int i = 0; i < H; ++i) {
    EXPECT_EQ(f.history[static_cast<std::size_t>(7 * i)], g.history[static_cast<std::size_t>(3 * i)]);
    EXPECT_EQ(f.history[static_cast<std::size_t>(7 * i + 1)], g.history[static_cast<std::size_t>(3 * i + 1)]);
    EXPECT_EQ(f.history[static_cast<std::size_t>(7 * i + 6)], g.history[static_cast<std::size_t>(3 * i + 2)]);
  }
  EXPECT_NE(cfg.fingerprint(), plain.fingerprint());
}

TEST(EncodeAgent, SocialGridPutsNeighboursInTheRightCells) {
  const scenario::Scenario s = test::straight_road(3, 40);
  FeatureConfig cfg;
  const auto obs = observe_recorded(s, 0, cfg.history_steps);
  // Car 0 at (0, 0); car 1 at 12 m ahead, 3.5 m left; car 2 at 24 m ahead in the same lane.
  const AgentFeatures f = encode_agent(obs, 0, MapSegments::from_scenario(s), cfg);
  ASSERT_EQ(f.neighbour_cells.size(), 2U);
  // Row 0 is farthest ahead (39 m), column 0 leftmost: 12 m ahead -> row 4, 3.5 m left -> col 0;
  // 24 m ahead -> row 2, centre col 1.
  EXPECT_EQ(f.neighbour_cells[0], 2 * 3 + 1);
  EXPECT_EQ(f.neighbour_cells[1], 4 * 3 + 0);
  // From the last car, both others are behind it.
  const AgentFeatures g = encode_agent(obs, 2, MapSegments::from_scenario(s), cfg);
  for (const int c : g.neighbour_cells) EXPECT_GT(c / 3, 6);
}

TEST(RasteriseMap, BoundariesAndMarkingsGetTheirValues) {
  const scenario::Scenario s = test::straight_road(1, 10);
  FeatureConfig cfg;
  std::vector<float> r;
  rasterise_map(MapSegments::from_scenario(s), AgentFrame{core::Vec2(0, 0), 0.0}, cfg, r);
  int boundary = 0, marking = 0;
  for (const float v : r) {
    boundary += v == 1.0F ? 1 : 0;
    marking += v == 0.5F ? 1 : 0;
  }
  // Three lines cross the 32-px-long raster: two road boundaries and one marking.
  EXPECT_NEAR(boundary, 2 * cfg.map_px, 4);
  EXPECT_NEAR(marking, cfg.map_px, 2);
  // The marking is 1.75 m left of the car: column (24 - 1.75) / 1.5 = 14.
  EXPECT_EQ(r[static_cast<std::size_t>(10 * cfg.map_px + 14)], 0.5F);
}

TEST(EncodeAgent, RejectsATargetWithoutObservation) {
  std::vector<core::ObservedObstacle> obs(1);
  obs[0].id = 7;
  obs[0].history.push_back({3, false, {}});
  EXPECT_THROW((void)encode_agent(obs, 0, MapSegments{}, FeatureConfig{}), std::invalid_argument);
}

TEST(Dataset, SamplesHaveMaskedFuturesAndSurviveTheCache) {
  const scenario::Scenario s = test::straight_road(4, 60);
  DatasetConfig cfg;
  cfg.stride_steps = 5;
  Dataset d;
  add_scenario_samples(s, 0, cfg, {}, d);
  ASSERT_GT(d.size(), 10U);
  const auto T = static_cast<std::size_t>(cfg.features.future_steps);
  bool saw_partial = false;
  for (std::size_t i = 0; i < d.size(); ++i) {
    float valid = 0;
    for (std::size_t t = 0; t < T; ++t) valid += d.future_mask[i * T + t];
    EXPECT_GE(valid, cfg.min_future_steps);
    saw_partial = saw_partial || valid < static_cast<float>(T);
    EXPECT_EQ(d.step[i] + static_cast<int>(valid) <= 60, true);
  }
  EXPECT_TRUE(saw_partial);  // samples near the end keep a masked future
  // Held-out obstacles are not targets.
  Dataset held;
  add_scenario_samples(s, 0, cfg, {100}, held);
  for (const int id : held.obstacle_id) EXPECT_NE(id, 100);
  EXPECT_LT(held.size(), d.size());

  const auto file = std::filesystem::temp_directory_path() / ("uap_ds_" + std::to_string(::getpid()) + ".bin");
  save_dataset(d, file);
  const Dataset r = load_dataset(file, cfg.features);
  EXPECT_EQ(r.history, d.history);
  EXPECT_EQ(r.future, d.future);
  EXPECT_EQ(r.map, d.map);
  EXPECT_EQ(r.nb_cell, d.nb_cell);
  EXPECT_EQ(r.step, d.step);
  FeatureConfig other = cfg.features;
  other.map_px = 16;
  EXPECT_THROW((void)load_dataset(file, other), std::runtime_error);
  other = cfg.features;
  other.kinematics = true;  // a position-only cache is not read as a kinematic one
  EXPECT_THROW((void)load_dataset(file, other), std::runtime_error);
  {
    DatasetConfig kin = cfg;
    kin.features.kinematics = true;
    Dataset k;
    add_scenario_samples(s, 0, kin, {}, k);
    ASSERT_EQ(k.size(), d.size());
    EXPECT_EQ(k.history.size(), d.history.size() / 3 * 7);
    EXPECT_EQ(k.nb_history.size(), d.nb_history.size() / 3 * 7);
    save_dataset(k, file);
    EXPECT_EQ(load_dataset(file, kin.features).history, k.history);
  }
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out << "UAPDSET1garbage";
  }
  try {
    (void)load_dataset(file, cfg.features);
    FAIL() << "a truncated cache must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos);
  }
  std::filesystem::remove(file);
}

TEST(ScenarioSplit, ReadsTheGeneratorsSplitAndRareBehaviours) {
  const auto dir = std::filesystem::temp_directory_path() / ("uap_split_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream(dir / "split.json") << R"({"ratio": "3:1:1", "seed": 1, "train": ["a.xml", "b.xml"],
      "validation": ["c.xml"], "test": ["d.xml"], "with_rare_behaviours": ["b.xml"]})";
    std::ofstream(dir / "manifest.csv") << "file,kind,seed,split,attempts,rare_behaviours\n"
                                        << "a.xml,highway,1,train,1,\n"
                                        << "b.xml,merge,2,train,1,1011:hard_brake:77;1012:late_cut_in:54\n";
  }
  const ScenarioSplit s = read_split(dir);
  ASSERT_EQ(s.train.size(), 2U);
  EXPECT_EQ(s.train[1], dir / "b.xml");
  EXPECT_EQ(s.rare_of(dir / "b.xml"), (HeldOut{1011, 1012}));
  EXPECT_TRUE(s.rare_of(dir / "a.xml").empty());
  EXPECT_EQ(resolve_scenarios(dir.string() + ":test"), std::vector<std::filesystem::path>{dir / "d.xml"});
  EXPECT_THROW((void)resolve_scenarios(dir.string() + ":nope"), std::runtime_error);
  std::filesystem::remove(dir / "split.json");
  try {
    (void)read_split(dir);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("split.json"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

TEST(Dataset, SubsetRepeatsSamplesForBootstrap) {
  const scenario::Scenario s = test::straight_road(3, 50);
  DatasetConfig cfg;
  Dataset d;
  add_scenario_samples(s, 0, cfg, {}, d);
  ASSERT_GE(d.size(), 3U);
  const Dataset b = d.subset({2, 2, 0});
  ASSERT_EQ(b.size(), 3U);
  EXPECT_EQ(b.obstacle_id[0], d.obstacle_id[2]);
  EXPECT_EQ(b.obstacle_id[1], d.obstacle_id[2]);
  EXPECT_EQ(b.nb_offset.back(), 2 * (d.nb_offset[3] - d.nb_offset[2]) + (d.nb_offset[1] - d.nb_offset[0]));
}

}  // namespace
}  // namespace uap::prediction
