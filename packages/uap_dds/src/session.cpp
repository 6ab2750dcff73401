// The localhost participant: profile lookup, the localhost-only check, endpoint QoS, stop flag.
#include "uap_dds/session.hpp"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <csignal>
#include <cstdlib>
#include <set>

namespace uap::dds {
namespace {

using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::types::ReturnCode_t;

std::string locator_problem(const Locator_t& l, const std::string& list) {
  if (l.kind == LOCATOR_KIND_SHM) return "";
  if (l.kind != LOCATOR_KIND_UDPv4) {
    return list + " has a locator of kind " + std::to_string(l.kind) + " (only UDPv4 127.0.0.1 and SHM allowed)";
  }
  const std::string ip = IPLocator::toIPv4string(l);
  if (ip != "127.0.0.1") return list + " has the address " + ip + " (only 127.0.0.1 allowed)";
  return "";
}

template <class List>
std::string list_problem(const List& list, const std::string& name, bool must_be_empty) {
  for (const auto& l : list) {
    if (must_be_empty) return name + " is not empty (multicast is off on the loopback-only profile)";
    if (auto p = locator_problem(l, name); !p.empty()) return p;
  }
  return "";
}

}  // namespace

int parse_domain_id(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  int v = -1;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || v < 0 || v > 232) {
    throw std::invalid_argument(what + " '" + text + "' is not a DDS domain id (an integer in [0, 232])");
  }
  return v;
}

int domain_id_from_environment() {
  for (const char* var : {"UAP_DDS_DOMAIN", "ROS_DOMAIN_ID"}) {
    if (const char* v = std::getenv(var); v != nullptr && *v != '\0') return parse_domain_id(v, var);
  }
  return 0;
}

std::filesystem::path profile_file() {
  std::error_code ec;
  if (const char* env = std::getenv("UAP_DDS_PROFILE"); env != nullptr && *env != '\0') {
    if (!std::filesystem::exists(env, ec)) throw DdsError(std::string("UAP_DDS_PROFILE: ") + env + ": no such file");
    return env;
  }
  for (const char* p : {UAP_DDS_INSTALL_PROFILE, UAP_DDS_SOURCE_PROFILE}) {
    if (std::filesystem::exists(p, ec)) return p;
  }
  throw DdsError(std::string("no Fast DDS profile: set UAP_DDS_PROFILE or install ") + UAP_DDS_INSTALL_PROFILE);
}

fdds::DomainParticipantQos localhost_participant_qos(const std::filesystem::path& profile) {
  static std::mutex m;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lk(m);
  auto* f = fdds::DomainParticipantFactory::get_instance();
  if (loaded.insert(profile.string()).second) {
    if (f->load_XML_profiles_file(profile.string()) != ReturnCode_t::RETCODE_OK) {
      loaded.erase(profile.string());
      throw DdsError(profile.string() + ": Fast DDS cannot load this XML profile file");
    }
  }
  fdds::DomainParticipantQos qos;
  if (f->get_participant_qos_from_profile(kProfileName, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(profile.string() + ": no participant profile '" + std::string(kProfileName) + "'");
  }
  return qos;
}

std::string localhost_problem(const fdds::DomainParticipantQos& qos) {
  namespace rtps = eprosima::fastdds::rtps;
  if (qos.transport().use_builtin_transports) return "builtin transports are on (they include UDPv4 on every interface)";
  if (qos.transport().user_transports.empty()) return "no user transport";
  for (const auto& t : qos.transport().user_transports) {
    if (std::dynamic_pointer_cast<rtps::SharedMemTransportDescriptor>(t)) continue;
    const auto udp = std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(t);
    if (!udp) return "a user transport is neither shared memory nor UDPv4";
    if (udp->interfaceWhiteList.size() != 1 || udp->interfaceWhiteList.front() != "127.0.0.1") {
      std::string wl;
      for (const auto& a : udp->interfaceWhiteList) wl += (wl.empty() ? "" : ",") + a;
      return "the UDPv4 transport's interface whitelist is [" + wl + "], not [127.0.0.1]";
    }
  }
  const auto& b = qos.wire_protocol().builtin;
  if (b.metatrafficUnicastLocatorList.empty()) {
    return "no metatraffic unicast locator (Fast DDS would then listen for multicast discovery)";
  }
  for (const auto& p : {list_problem(b.metatrafficUnicastLocatorList, "metatrafficUnicastLocatorList", false),
                        list_problem(b.metatrafficMulticastLocatorList, "metatrafficMulticastLocatorList", true),
                        list_problem(b.initialPeersList, "initialPeersList", false),
                        list_problem(qos.wire_protocol().default_unicast_locator_list, "defaultUnicastLocatorList", false),
                        list_problem(qos.wire_protocol().default_multicast_locator_list, "defaultMulticastLocatorList", true)}) {
    if (!p.empty()) return p;
  }
  if (b.initialPeersList.empty()) return "no initial peer on 127.0.0.1 (discovery would need multicast)";
  return "";
}

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
void on_stop_signal(int) { stop_requested().store(true); }
}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

Session::Session(int domain_id, int participant_id, const std::string& name, const fdds::DomainParticipantQos& qos_in)
    : domain_id_(domain_id) {
  if (const std::string p = localhost_problem(qos_in); !p.empty()) {
    throw DdsError(name + ": refusing a participant that is not localhost-only: " + p);
  }
  fdds::DomainParticipantQos qos = qos_in;
  qos.name(name);
  qos.wire_protocol().participant_id = participant_id;
  participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError(name + ": Fast DDS refused the participant on domain " + std::to_string(domain_id) +
                   " (participant id " + std::to_string(participant_id) + " already taken on this domain?)");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    throw DdsError(name + ": cannot create a publisher / subscriber");
  }
}

Session::~Session() {
  if (participant_ != nullptr) {
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
}

fdds::Topic* Session::topic(const std::string& name, fdds::TypeSupport type) {
  if (auto* d = participant_->lookup_topicdescription(name)) {
    if (auto* t = dynamic_cast<fdds::Topic*>(d)) return t;
  }
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register the type " + type.get_type_name());
    }
  }
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create the topic " + name);
  return t;
}

namespace {
/// `q` made lock-step; writers and readers take the same settings.
template <class Qos>
Qos lockstep(Qos q) {
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  return q;
}
}  // namespace

fdds::DataWriterQos lockstep_writer_qos() { return lockstep(fdds::DATAWRITER_QOS_DEFAULT); }

fdds::DataReaderQos lockstep_reader_qos() { return lockstep(fdds::DATAREADER_QOS_DEFAULT); }

}  // namespace uap::dds
