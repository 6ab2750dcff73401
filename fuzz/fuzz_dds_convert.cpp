// libFuzzer target: DDS message bytes -> the fastddsgen types (Fast CDR) -> uap::dds::from_msg
// (convert.cpp), for the three messages a node takes from a peer. The first byte picks the message
// (dds_cdr.hpp). Documented errors: Fast CDR's exception for a short or malformed payload (the
// PubSubType drops the sample) and MessageError from from_msg; anything else is a bug.
#include "dds_cdr.hpp"
#include "uap_dds/convert.hpp"

#include <fastcdr/exceptions/Exception.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace {

template <class Message>
void convert(std::vector<char>& payload) {
  Message message;
  try {
    uap::fuzz::deserialize(payload, message);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return;  // not a sample of this type
  }
  try {
    (void)uap::dds::from_msg(message);
  } catch (const uap::dds::MessageError&) {
    // the documented error path: the message, the field and the problem
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  std::vector<char> payload(reinterpret_cast<const char*>(data) + 1, reinterpret_cast<const char*>(data) + size);
  switch (static_cast<uap::fuzz::MessageKind>(data[0] % uap::fuzz::kMessageKinds)) {
    case uap::fuzz::MessageKind::observation: convert<uap_msgs::Observation>(payload); break;
    case uap::fuzz::MessageKind::prediction_set: convert<uap_msgs::PredictionSet>(payload); break;
    case uap::fuzz::MessageKind::planned_trajectory: convert<uap_msgs::PlannedTrajectory>(payload); break;
  }
  return 0;
}
