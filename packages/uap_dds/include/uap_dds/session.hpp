// One Fast DDS participant of the closed loop (localhost-only profile, domain from the
// environment) and typed, lock-step endpoints: reliable, keep-last 1, volatile. Readers wait for a
// sample with a timeout and notice a peer that went away; writers wait for matching. Nobody
// sleeps for discovery.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace uap::dds {

namespace fdds = eprosima::fastdds::dds;

/// A DDS set-up that failed (profile, participant, topic, endpoint) or a peer that did not come.
class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Topic names of the closed loop.
inline constexpr const char* kObservationTopic = "uap/observations";
inline constexpr const char* kPredictionTopic = "uap/predictions";
inline constexpr const char* kTrajectoryTopic = "uap/trajectory";

/// Parses a domain id (an integer in [0, 232]); throws std::invalid_argument naming `what`.
[[nodiscard]] int parse_domain_id(const std::string& text, const std::string& what);
/// UAP_DDS_DOMAIN, then ROS_DOMAIN_ID, else 0 (throws std::invalid_argument for a bad value).
[[nodiscard]] int domain_id_from_environment();

/// The localhost profile: $UAP_DDS_PROFILE, the installed share/uap_dds/fastdds/uap_localhost.xml,
/// then the source tree's third_party_configs/fastdds/uap_localhost.xml. Throws DdsError when none exists.
[[nodiscard]] std::filesystem::path profile_file();
inline constexpr const char* kProfileName = "uap_localhost";

/// The participant QoS of the profile (loaded once per process). Throws DdsError.
[[nodiscard]] fdds::DomainParticipantQos localhost_participant_qos(const std::filesystem::path& profile = profile_file());

/// What makes a participant QoS reach beyond this machine (builtin transports on, a transport
/// that is neither shared memory nor UDPv4 whitelisted to 127.0.0.1 alone, a multicast or
/// non-loopback locator, an initial peer elsewhere), or "" when it is localhost-only.
[[nodiscard]] std::string localhost_problem(const fdds::DomainParticipantQos& qos);

/// Set by SIGINT / SIGTERM in the nodes (install_stop_handlers); every wait gives up when set.
std::atomic<bool>& stop_requested();
void install_stop_handlers();

enum class WaitResult { received, timeout, peer_gone, stopped };

/// A participant with one publisher and one subscriber. Participant ids are fixed per role (the
/// profile's unicast discovery reaches ids 0..3 of the domain): sim 0, prediction 1, planner 2.
class Session {
 public:
  /// Throws DdsError when the QoS is not localhost-only or Fast DDS refuses the participant.
  Session(int domain_id, int participant_id, const std::string& name,
          const fdds::DomainParticipantQos& qos = localhost_participant_qos());
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  [[nodiscard]] fdds::DomainParticipant* participant() const { return participant_; }
  [[nodiscard]] fdds::Publisher* publisher() const { return publisher_; }
  [[nodiscard]] fdds::Subscriber* subscriber() const { return subscriber_; }
  [[nodiscard]] int domain_id() const { return domain_id_; }
  /// The topic of a type (registers the type on first use). Throws DdsError.
  fdds::Topic* topic(const std::string& name, fdds::TypeSupport type);

 private:
  int domain_id_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

/// Lock-step QoS: reliable, keep-last 1, volatile.
[[nodiscard]] fdds::DataWriterQos lockstep_writer_qos();
[[nodiscard]] fdds::DataReaderQos lockstep_reader_qos();

namespace detail {
using Clock = std::chrono::steady_clock;
inline constexpr std::chrono::milliseconds kStopPoll{50};

/// The time point `timeout_s` from now.
inline Clock::time_point deadline(double timeout_s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
}

/// What writers and readers share: the count of matched peers (their listener reports it) and
/// waiting on it. Every wait gives up at its deadline or on a stop request.
class Matching {
 public:
  Matching() = default;
  Matching(const Matching&) = delete;
  Matching& operator=(const Matching&) = delete;

  /// Waits until `n` peers have matched (writer side: from then on delivery is reliable).
  [[nodiscard]] WaitResult wait_matched(int n, double timeout_s) {
    std::unique_lock<std::mutex> lk(mutex_);
    const auto until = deadline(timeout_s);
    while (matched_ < n) {
      if (const auto r = pause(lk, until)) return *r;
    }
    return WaitResult::received;
  }
  [[nodiscard]] int matched() const {
    std::lock_guard<std::mutex> lk(mutex_);
    return matched_;
  }
  /// True when a peer had matched and all have gone since (a killed peer).
  [[nodiscard]] bool peer_gone() const {
    std::lock_guard<std::mutex> lk(mutex_);
    return gone();
  }

 protected:
  ~Matching() = default;

  /// What the listener heard: `count` peers match now.
  void set_matched(int count) {
    {
      std::lock_guard<std::mutex> lk(mutex_);
      matched_ = count;
      if (matched_ > 0) ever_matched_ = true;
    }
    cv_.notify_all();
  }
  /// peer_gone() with mutex_ held.
  [[nodiscard]] bool gone() const { return ever_matched_ && matched_ == 0; }
  /// One turn of a wait holding `lk` on mutex_: stopped or past `until` (returned), else sleeps
  /// until notified or the next look at the stop flag.
  [[nodiscard]] std::optional<WaitResult> pause(std::unique_lock<std::mutex>& lk, Clock::time_point until) {
    if (stop_requested()) return WaitResult::stopped;
    if (Clock::now() >= until) return WaitResult::timeout;
    cv_.wait_until(lk, std::min(until, Clock::now() + kStopPoll));
    return std::nullopt;
  }

  mutable std::mutex mutex_;
  std::condition_variable cv_;

 private:
  int matched_ = 0;
  bool ever_matched_ = false;
};

/// A DataWriter or DataReader of a session, owned: created on its topic with the lock-step QoS
/// and the listener, deleted (listener detached first) with this. Throws DdsError.
template <class Entity>
class Endpoint {
  static constexpr bool kWriter = std::is_same_v<Entity, fdds::DataWriter>;

 public:
  using Listener = std::conditional_t<kWriter, fdds::DataWriterListener, fdds::DataReaderListener>;

  Endpoint(Session& session, const std::string& topic_name, fdds::TypeSupport type, Listener* listener)
      : session_(session) {
    fdds::Topic* t = session.topic(topic_name, type);
    if constexpr (kWriter) {
      entity_ = session.publisher()->create_datawriter(t, lockstep_writer_qos(), listener);
    } else {
      entity_ = session.subscriber()->create_datareader(t, lockstep_reader_qos(), listener);
    }
    if (entity_ == nullptr) {
      throw DdsError(std::string("cannot create the ") + (kWriter ? "writer" : "reader") + " of topic " + topic_name);
    }
  }
  ~Endpoint() {
    entity_->set_listener(nullptr);
    if constexpr (kWriter) {
      session_.publisher()->delete_datawriter(entity_);
    } else {
      session_.subscriber()->delete_datareader(entity_);
    }
  }
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  Entity* operator->() const { return entity_; }

 private:
  Session& session_;
  Entity* entity_ = nullptr;
};
}  // namespace detail

/// A typed writer. `Msg` is a generated IDL type, `PubSub` its generated TopicDataType.
template <class Msg, class PubSub>
class Writer : public fdds::DataWriterListener, public detail::Matching {
 public:
  Writer(Session& session, const std::string& topic_name)
      : topic_(topic_name), writer_(session, topic_name, fdds::TypeSupport(new PubSub()), this) {}

  /// Throws DdsError when Fast DDS refuses the sample.
  void write(Msg& msg) {
    if (!writer_->write(&msg)) throw DdsError("cannot write a sample on topic " + topic_);
  }
  /// Waits until the matched readers acknowledged everything written (before shutting down).
  bool flush(double timeout_s) {
    eprosima::fastrtps::Duration_t d(timeout_s);
    return writer_->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    set_matched(info.current_count);
  }

 private:
  std::string topic_;
  detail::Endpoint<fdds::DataWriter> writer_;  // last: its listener (this) needs everything above
};

/// A typed reader: samples queue up (a few, keep-last 1 on the wire) until a wait takes them.
template <class Msg, class PubSub>
class Reader : public fdds::DataReaderListener, public detail::Matching {
 public:
  Reader(Session& session, const std::string& topic_name)
      : reader_(session, topic_name, fdds::TypeSupport(new PubSub()), this) {}

  /// Takes queued samples until one is `accept`ed (older ones are dropped; each still becomes
  /// latest()). Returns peer_gone at once when every writer has gone and nothing is queued.
  [[nodiscard]] WaitResult wait(const std::function<bool(const Msg&)>& accept, double timeout_s, Msg& out) {
    std::unique_lock<std::mutex> lk(mutex_);
    const auto until = detail::deadline(timeout_s);
    for (;;) {
      while (!queue_.empty()) {
        Msg m = std::move(queue_.front());
        queue_.pop_front();
        if (accept(m)) {
          out = std::move(m);
          return WaitResult::received;
        }
      }
      if (gone()) return WaitResult::peer_gone;
      if (const auto r = pause(lk, until)) return *r;
    }
  }
  /// The most recent sample received, taken or not.
  [[nodiscard]] std::optional<Msg> latest() const {
    std::lock_guard<std::mutex> lk(mutex_);
    return latest_;
  }

  void on_data_available(fdds::DataReader* reader) override {
    Msg m;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&m, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      {
        std::lock_guard<std::mutex> lk(mutex_);
        latest_ = m;
        queue_.push_back(m);
        if (queue_.size() > kMaxQueue) queue_.pop_front();
      }
      cv_.notify_all();
    }
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& info) override {
    set_matched(info.current_count);
  }

 private:
  static constexpr std::size_t kMaxQueue = 8;
  std::deque<Msg> queue_;
  std::optional<Msg> latest_;
  detail::Endpoint<fdds::DataReader> reader_;  // last: its listener (this) needs everything above
};

}  // namespace uap::dds
