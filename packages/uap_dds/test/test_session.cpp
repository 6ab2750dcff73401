// The participants run on loopback / shared memory only (the shipped profile passes the check,
// anything reaching further is refused), the domain id comes from the environment, and the
// lock-step endpoints deliver large samples exactly, time out and notice a peer that left.
#include "clean_shared_memory.hpp"
#include "uap_dds/convert.hpp"
#include "uap_dds/launch.hpp"
#include "uap_dds/msg/uap_msgsPubSubTypes.h"
#include "uap_dds/session.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>

namespace uap::dds {
namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

TEST(Profile, ShippedProfileIsLocalhostOnly) {
  const auto file = profile_file();
  EXPECT_EQ(file.filename(), "uap_localhost.xml");
  const auto qos = localhost_participant_qos(file);
  EXPECT_EQ(localhost_problem(qos), "");
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  bool shm = false, udp = false;
  for (const auto& t : qos.transport().user_transports) {
    if (auto s = std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t)) {
      shm = true;
      EXPECT_GE(s->segment_size(), 4U * 1024U * 1024U) << "large PredictionSets need a raised segment";
    }
    if (auto u = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(t)) {
      udp = true;
      EXPECT_EQ(u->interfaceWhiteList, std::vector<std::string>{"127.0.0.1"});
    }
  }
  EXPECT_TRUE(shm);
  EXPECT_TRUE(udp);
  EXPECT_TRUE(qos.wire_protocol().builtin.metatrafficMulticastLocatorList.empty());
}

TEST(Profile, ParticipantsOnOtherInterfacesAreRefused) {
  const auto good = localhost_participant_qos();
  {
    auto q = good;
    q.transport().use_builtin_transports = true;
    EXPECT_NE(localhost_problem(q).find("builtin transports"), std::string::npos);
    EXPECT_THROW(Session(161, 0, "test", q), DdsError);
  }
  {
    auto q = good;
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->interfaceWhiteList = {"0.0.0.0"};
    q.transport().user_transports.push_back(udp);
    EXPECT_NE(localhost_problem(q).find("[0.0.0.0]"), std::string::npos) << localhost_problem(q);
    try {
      Session s(161, 0, "refused", q);
      ADD_FAILURE() << "a participant whitelisting 0.0.0.0 was created";
    } catch (const DdsError& e) {
      EXPECT_NE(std::string(e.what()).find("not localhost-only"), std::string::npos) << e.what();
    }
  }
  {
    auto q = good;
    q.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
    EXPECT_NE(localhost_problem(q).find("whitelist is []"), std::string::npos) << localhost_problem(q);
  }
  {
    auto q = good;
    Locator_t peer;
    IPLocator::setIPv4(peer, "192.168.1.20");
    q.wire_protocol().builtin.initialPeersList.push_back(peer);
    EXPECT_NE(localhost_problem(q).find("192.168.1.20"), std::string::npos) << localhost_problem(q);
  }
  {
    auto q = good;
    Locator_t mc;
    IPLocator::setIPv4(mc, "239.255.0.1");
    q.wire_protocol().builtin.metatrafficMulticastLocatorList.push_back(mc);
    EXPECT_NE(localhost_problem(q).find("metatrafficMulticastLocatorList"), std::string::npos);
  }
  {
    auto q = good;
    q.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
    EXPECT_NE(localhost_problem(q).find("metatraffic unicast"), std::string::npos);
  }
}

TEST(Domain, ComesFromTheEnvironment) {
  ::setenv("UAP_DDS_DOMAIN", "42", 1);
  ::setenv("ROS_DOMAIN_ID", "7", 1);
  EXPECT_EQ(domain_id_from_environment(), 42);
  ::unsetenv("UAP_DDS_DOMAIN");
  EXPECT_EQ(domain_id_from_environment(), 7);
  ::setenv("UAP_DDS_DOMAIN", "300", 1);
  try {
    (void)domain_id_from_environment();
    ADD_FAILURE() << "domain 300 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("UAP_DDS_DOMAIN '300'"), std::string::npos) << e.what();
  }
  ::setenv("UAP_DDS_DOMAIN", "4x", 1);
  EXPECT_THROW((void)domain_id_from_environment(), std::invalid_argument);
  ::unsetenv("UAP_DDS_DOMAIN");
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(domain_id_from_environment(), 0);
}

using PredWriter = Writer<uap_msgs::PredictionSet, uap_msgs::PredictionSetPubSubType>;
using PredReader = Reader<uap_msgs::PredictionSet, uap_msgs::PredictionSetPubSubType>;

core::PredictionSet ensemble(int obstacles) {
  core::PredictionSet p;
  p.t0_s = 1.2;
  for (int i = 0; i < obstacles; ++i) {
    core::ObstaclePrediction o(i, core::ObstacleType::car, 4.5, 1.8, 5, 3, 30);
    for (int m = 0; m < 5; ++m) {
      for (int k = 0; k < 3; ++k) {
        o.set_weight(m, k, 1.0 / 3.0);
        for (int t = 0; t < 30; ++t) o.at(m, k, t).mean = core::Vec2(0.1 * i + m, 0.7 * t + k / 3.0);
      }
    }
    p.obstacles.push_back(o);
  }
  return p;
}

TEST(Endpoints, LargeSampleArrivesExactlyAndPeerLossIsNoticed) {
  Session rx(162, 0, "rx");
  PredReader reader(rx, kPredictionTopic);
  const core::PredictionSet sent = ensemble(20);  // ~ 0.45 MB: beyond the default SHM segment
  {
    Session tx(162, 1, "tx");
    PredWriter writer(tx, kPredictionTopic);
    ASSERT_EQ(writer.wait_matched(1, 10.0), WaitResult::received) << "no match within 10 s";
    ASSERT_EQ(reader.wait_matched(1, 10.0), WaitResult::received);
    uap_msgs::PredictionSet m = to_msg(sent, 3, 4);
    writer.write(m);
    uap_msgs::PredictionSet got;
    ASSERT_EQ(reader.wait([](const uap_msgs::PredictionSet& s) { return s.cycle() == 3; }, 10.0, got), WaitResult::received);
    const core::PredictionSet back = from_msg(got);
    ASSERT_EQ(back.obstacles.size(), 20U);
    EXPECT_EQ(back.obstacles[19].at(4, 2, 29).mean, sent.obstacles[19].at(4, 2, 29).mean);
    EXPECT_EQ(back.obstacles[7].weight(2, 1), 1.0 / 3.0);

    // Nothing more comes: the wait ends at its timeout, not later.
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(reader.wait([](const uap_msgs::PredictionSet&) { return true; }, 0.3, got), WaitResult::timeout);
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GE(waited, 0.29);
    EXPECT_LT(waited, 2.0);
  }
  // The writer's participant is gone: the reader says so instead of waiting out its timeout.
  uap_msgs::PredictionSet got;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(reader.wait([](const uap_msgs::PredictionSet&) { return true; }, 30.0, got), WaitResult::peer_gone);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);
}

TEST(Endpoints, MatchingTimesOutWithoutPeer) {
  Session s(163, 0, "alone");
  PredWriter writer(s, kPredictionTopic);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(writer.wait_matched(1, 0.5), WaitResult::timeout);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3.0);
}

}  // namespace
}  // namespace uap::dds
