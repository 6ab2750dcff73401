// The FLOP count: the default network's parts against products worked out by hand from the layer
// shapes in the README's Design section, and how the ensemble count scales.
#include "uap_prediction/flops.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace uap::prediction {
namespace {

NetworkConfig lau4() {
  NetworkConfig c;  // defaults = the shipped sau_lau_eu sizes
  c.head = HeadKind::lau;
  c.modes = 4;
  return c;
}

TEST(NetworkFlops, MultiplyAddsOfTheDefaultNetworkByPart) {
  const NetworkFlops n = network_flops(lau4());
  // 30 steps x (embed 3x16, W_ih 16x96, W_hh 32x96), 2 per multiply-add.
  EXPECT_DOUBLE_EQ(n.encoder_per_history.fma, 30.0 * 2 * (3 * 16 + 16 * 96 + 32 * 96));
  // 3x3 conv 32 -> 32 at 11 x 1 outputs, 3x1 conv 32 -> 8 at 9 x 1.
  EXPECT_DOUBLE_EQ(n.social.fma, 2.0 * (32 * 9 * 32 * 11 + 32 * 3 * 8 * 9));
  // 1 -> 8 at 32 x 32, 8 -> 16 at 16 x 16, 16 -> 16 at 8 x 8, Linear 256 -> 32.
  EXPECT_DOUBLE_EQ(n.map.fma, 2.0 * (9 * 8 * 1024 + 8 * 9 * 16 * 256 + 16 * 9 * 16 * 64 + 256 * 32));
  // dynamics 32 -> 16, weights 88 -> 4 (context = 16 + 40 + 32).
  EXPECT_DOUBLE_EQ(n.context.fma, 2.0 * (32 * 16 + 88 * 4));
  // Input projection once (88 + 4 -> 144), 30 x W_hh (48 -> 144), 30 x Linear 48 -> 5.
  EXPECT_DOUBLE_EQ(n.decoder_per_mode.fma, 2.0 * (92 * 144 + 30 * 48 * 144 + 30 * 48 * 5));
  EXPECT_GT(n.decoder_per_mode.elementwise, 30.0 * 11 * 48);
}

TEST(NetworkFlops, PerObstacleCountsEveryNeighbourHistoryAndEveryMode) {
  const NetworkFlops n = network_flops(lau4());
  const FlopCount none = n.per_obstacle(0), three = n.per_obstacle(3);
  EXPECT_DOUBLE_EQ(three.fma - none.fma, 3.0 * n.encoder_per_history.fma);
  EXPECT_DOUBLE_EQ(none.fma, n.encoder_per_history.fma + n.social.fma + n.map.fma + n.context.fma +
                                 4.0 * n.decoder_per_mode.fma);
  NetworkConfig sau;
  EXPECT_LT(network_flops(sau).per_obstacle(0).total(), none.total());
}

TEST(EnsembleFlops, ScalesWithMembersAndObstacles) {
  const NetworkConfig c = lau4();
  const std::vector<int> nb{2, 0, 5};
  const FlopCount one = ensemble_flops(c, 1, nb), five = ensemble_flops(c, 5, nb);
  EXPECT_DOUBLE_EQ(five.total(), 5.0 * one.total());
  const NetworkFlops n = network_flops(c);
  EXPECT_DOUBLE_EQ(one.total(), n.per_obstacle(2).total() + n.per_obstacle(0).total() + n.per_obstacle(5).total());
  EXPECT_DOUBLE_EQ(ensemble_flops(c, 5, {}).total(), 0.0);
}

}  // namespace
}  // namespace uap::prediction
