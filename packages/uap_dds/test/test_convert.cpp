// Round trips uap_core <-> IDL types are exact (bit for bit, through real CDR serialisation), and
// malformed messages are refused with a message naming the field.
#include "uap_dds/convert.hpp"
#include "uap_dds/msg/uap_msgsPubSubTypes.h"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace uap::dds {
namespace {

// Values that a lossy conversion (float, text) would change.
double tricky(std::mt19937_64& rng) {
  static const double special[] = {0.1, -0.0, 1e-310, std::numeric_limits<double>::max(), 1.0 / 3.0, -7.123456789012345e-5};
  std::uniform_int_distribution<int> pick(0, 9);
  const int i = pick(rng);
  if (i < 6) return special[i];
  return std::uniform_real_distribution<double>(-1e3, 1e3)(rng);
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// Serialises and deserialises with the generated TopicDataType: what really crosses processes.
template <class PubSub, class Msg>
Msg through_cdr(Msg& m) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  EXPECT_TRUE(type.serialize(&m, &payload));
  Msg back;
  EXPECT_TRUE(type.deserialize(&payload, &back));
  return back;
}

core::State random_state(std::mt19937_64& rng) {
  return {tricky(rng), tricky(rng), tricky(rng), tricky(rng), tricky(rng), tricky(rng), tricky(rng)};
}

void expect_same(const core::State& a, const core::State& b) {
  EXPECT_TRUE(same_bits(a.t_s, b.t_s));
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.y, b.y));
  EXPECT_TRUE(same_bits(a.yaw, b.yaw));
  EXPECT_TRUE(same_bits(a.v, b.v));
  EXPECT_TRUE(same_bits(a.a, b.a));
  EXPECT_TRUE(same_bits(a.curvature, b.curvature));
}

TEST(Convert, ObservationRoundTripIsExact) {
  std::mt19937_64 rng(7);
  CycleInput in;
  in.cycle = 12;
  in.step = 40;
  in.t0_s = 4.000000000000001;
  in.horizon_steps = 30;
  in.dt_s = 0.1;
  in.ego = random_state(rng);
  for (int i = 0; i < 4; ++i) {
    core::ObservedObstacle o;
    o.id = 100 + i;
    o.type = static_cast<core::ObstacleType>(i * 3);
    o.length_m = tricky(rng);
    o.width_m = tricky(rng);
    for (int k = 0; k < 30; ++k) o.history.push_back({k, (k % 4) != 0, random_state(rng)});
    in.obstacles.push_back(o);
  }
  uap_msgs::Observation m = to_msg(in);
  const CycleInput back = from_msg(through_cdr<uap_msgs::ObservationPubSubType>(m));
  EXPECT_EQ(back.cycle, 12);
  EXPECT_EQ(back.step, 40);
  EXPECT_TRUE(same_bits(back.t0_s, in.t0_s));
  EXPECT_EQ(back.horizon_steps, 30);
  expect_same(back.ego, in.ego);
  ASSERT_EQ(back.obstacles.size(), in.obstacles.size());
  for (std::size_t i = 0; i < in.obstacles.size(); ++i) {
    const auto& a = in.obstacles[i];
    const auto& b = back.obstacles[i];
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.type, b.type);
    EXPECT_TRUE(same_bits(a.length_m, b.length_m));
    ASSERT_EQ(a.history.size(), b.history.size());
    for (std::size_t k = 0; k < a.history.size(); ++k) {
      EXPECT_EQ(a.history[k].step, b.history[k].step);
      EXPECT_EQ(a.history[k].observed, b.history[k].observed);
      expect_same(a.history[k].state, b.history[k].state);
    }
  }
}

core::PredictionSet random_predictions(std::mt19937_64& rng, int obstacles, int members, int modes, int steps) {
  core::PredictionSet p;
  p.t0_s = 2.3;
  p.dt_s = 0.1;
  p.age_s = 0.2;
  for (int i = 0; i < obstacles; ++i) {
    core::ObstaclePrediction o(i + 1, core::ObstacleType::truck, tricky(rng), tricky(rng), members, modes, steps);
    o.set_initial_heading(tricky(rng));
    o.set_initial_speed(tricky(rng));
    for (int m = 0; m < members; ++m) {
      for (int k = 0; k < modes; ++k) {
        o.set_weight(m, k, tricky(rng));
        for (int t = 0; t < steps; ++t) {
          auto& g = o.at(m, k, t);
          g.mean = core::Vec2(tricky(rng), tricky(rng));
          g.cov << tricky(rng), tricky(rng), tricky(rng), tricky(rng);  // deliberately asymmetric
        }
      }
    }
    p.obstacles.push_back(o);
  }
  return p;
}

TEST(Convert, PredictionSetRoundTripIsExact) {
  std::mt19937_64 rng(11);
  const core::PredictionSet p = random_predictions(rng, 3, 5, 3, 30);
  uap_msgs::PredictionSet m = to_msg(p, 9, 23);
  const uap_msgs::PredictionSet wire = through_cdr<uap_msgs::PredictionSetPubSubType>(m);
  EXPECT_EQ(wire.cycle(), 9);
  EXPECT_EQ(wire.step(), 23);
  const core::PredictionSet b = from_msg(wire);
  EXPECT_TRUE(same_bits(b.t0_s, p.t0_s));
  EXPECT_TRUE(same_bits(b.age_s, p.age_s));
  ASSERT_EQ(b.obstacles.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& x = p.obstacles[i];
    const auto& y = b.obstacles[i];
    EXPECT_EQ(x.obstacle_id(), y.obstacle_id());
    EXPECT_EQ(x.type(), y.type());
    EXPECT_EQ(y.members(), 5);
    EXPECT_EQ(y.modes(), 3);
    EXPECT_EQ(y.steps(), 30);
    EXPECT_TRUE(same_bits(x.initial_heading(), y.initial_heading()));
    EXPECT_TRUE(same_bits(x.initial_speed(), y.initial_speed()));
    for (int mm = 0; mm < 5; ++mm) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(same_bits(x.weight(mm, k), y.weight(mm, k)));
        for (int t = 0; t < 30; ++t) {
          for (int e = 0; e < 2; ++e) EXPECT_TRUE(same_bits(x.at(mm, k, t).mean(e), y.at(mm, k, t).mean(e)));
          for (int e = 0; e < 4; ++e) EXPECT_TRUE(same_bits(x.at(mm, k, t).cov(e), y.at(mm, k, t).cov(e)));
        }
      }
    }
  }
}

TEST(Convert, TrajectoryRoundTripIsExact) {
  std::mt19937_64 rng(3);
  CycleOutput out;
  out.cycle = 5;
  out.step = 17;
  out.status = core::PlanStatus::fallback;
  out.reason = "nlp_failed";
  out.trajectory.dt_s = 0.1;
  for (int i = 0; i < 31; ++i) out.trajectory.states.push_back(random_state(rng));
  out.timings = {tricky(rng), tricky(rng), tricky(rng), tricky(rng), tricky(rng)};
  out.has_risk = true;
  out.risk_prediction = 1.0 / 7.0;
  out.prediction_aged = true;
  out.prediction_age_s = 0.30000000000000004;
  uap_msgs::PlannedTrajectory m = to_msg(out);
  const CycleOutput b = from_msg(through_cdr<uap_msgs::PlannedTrajectoryPubSubType>(m));
  EXPECT_EQ(b.cycle, 5);
  EXPECT_EQ(b.status, core::PlanStatus::fallback);
  EXPECT_EQ(b.reason, "nlp_failed");
  ASSERT_EQ(b.trajectory.states.size(), 31U);
  for (std::size_t i = 0; i < 31; ++i) expect_same(b.trajectory.states[i], out.trajectory.states[i]);
  EXPECT_TRUE(same_bits(b.timings.total_ms, out.timings.total_ms));
  EXPECT_TRUE(same_bits(b.timings.refine_ms, out.timings.refine_ms));
  EXPECT_TRUE(same_bits(b.risk_prediction, out.risk_prediction));
  EXPECT_TRUE(b.prediction_aged);
  EXPECT_TRUE(same_bits(b.prediction_age_s, out.prediction_age_s));
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const MessageError& e) {
    return e.what();
  }
  return "";
}

TEST(Convert, MalformedMessagesNameTheField) {
  std::mt19937_64 rng(5);
  uap_msgs::PredictionSet m = to_msg(random_predictions(rng, 1, 2, 2, 4), 0, 0);
  m.obstacles()[0].gaussians().pop_back();
  const std::string e1 = error_of([&] { (void)from_msg(m); });
  EXPECT_NE(e1.find("obstacle 1"), std::string::npos) << e1;
  EXPECT_NE(e1.find("Gaussian values"), std::string::npos) << e1;

  m = to_msg(random_predictions(rng, 1, 2, 2, 4), 0, 0);
  m.obstacles()[0].weights().push_back(0.5);
  EXPECT_NE(error_of([&] { (void)from_msg(m); }).find("5 weights for 2 members x 2 modes"), std::string::npos);

  m.obstacles()[0].type(99);
  m.obstacles()[0].weights().pop_back();
  EXPECT_NE(error_of([&] { (void)from_msg(m); }).find("obstacle type 99 is out of range"), std::string::npos);

  uap_msgs::PlannedTrajectory t;
  t.status(7);
  EXPECT_NE(error_of([&] { (void)from_msg(t); }).find("status 7 is out of range"), std::string::npos);

  uap_msgs::Observation o = to_msg(CycleInput{});
  o.dt_s(0.0);
  EXPECT_NE(error_of([&] { (void)from_msg(o); }).find("dt_s"), std::string::npos);
}

// Found by fuzz_dds_convert (fuzz/README.md): a PredictionSet whose obstacle has 0 modes (or 0
// members: no weights and no Gaussians expected, so the size checks passed) made the
// ObstaclePrediction constructor throw std::invalid_argument out of from_msg, which the nodes do
// not expect from a peer's message. The minimised CDR payload (big-endian), as DDS hands it over:
TEST(Convert, ZeroModesOrMembersIsAMessageError) {
  const std::vector<unsigned char> bytes = {
      0x00, 0x00, 0x01, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00,
      0x03, 0x00, 0x00, 0x00, 0x03, 0x00, 0x00, 0x00, 0x33, 0x33, 0x33, 0x33, 0x33, 0x33, 0xd3, 0x3f,
      0x9a, 0x99, 0x99, 0x96, 0x99, 0x99, 0xb9, 0x3f, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x9a, 0x99, 0x00,
      0x99, 0x99, 0x99, 0x99, 0xb9, 0x3f, 0x00, 0x00, 0x00, 0x32, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x3f, 0x00, 0x00, 0x00,
      0x32, 0x00, 0x00, 0x00, 0x40, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00,
  };
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  uap_msgs::PredictionSetPubSubType type;
  uap_msgs::PredictionSet m;
  ASSERT_TRUE(type.deserialize(&payload, &m));
  ASSERT_EQ(m.obstacles().size(), 1u);
  EXPECT_EQ(m.obstacles()[0].members(), 1 << 30);
  EXPECT_EQ(m.obstacles()[0].modes(), 0);
  const std::string e = error_of([&] { (void)from_msg(m); });
  EXPECT_NE(e.find("PredictionSet: obstacle 0: bad size (members 1073741824, modes 0, steps 0; needs members >= 1"),
            std::string::npos) << e;

  // the same for zero members (the fuzzer's first, unminimised input), built directly
  uap_msgs::PredictionSet z;
  z.obstacles().resize(1);
  z.obstacles()[0].modes(224);
  EXPECT_NE(error_of([&] { (void)from_msg(z); }).find("(members 0, modes 224, steps 0; needs"), std::string::npos);
}

}  // namespace
}  // namespace uap::dds
