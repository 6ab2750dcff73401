// The CDR framing the DDS harness and its seed generator share: one selector byte (which message
// type follows), then the payload as Fast DDS hands it to a type's deserialize (encapsulation
// header, then the Fast CDR body), read the way the fastddsgen PubSubTypes read it.
#pragma once

#include "uap_dds/msg/uap_msgs.h"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cstdint>
#include <vector>

namespace uap::fuzz {

/// The messages a node deserializes from a peer (the selector byte, modulo kMessageKinds).
enum class MessageKind : std::uint8_t { observation = 0, prediction_set = 1, planned_trajectory = 2 };
inline constexpr int kMessageKinds = 3;

/// `message` as the bytes DDS carries (encapsulation + body), behind its selector byte.
template <class Message>
std::vector<char> framed(MessageKind kind, const Message& message) {
  std::vector<char> out(1 + 8 + Message::getCdrSerializedSize(message));
  out[0] = static_cast<char>(kind);
  eprosima::fastcdr::FastBuffer buffer(out.data() + 1, out.size() - 1);
  eprosima::fastcdr::Cdr ser(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  message.serialize(ser);
  out.resize(1 + ser.getSerializedDataLength());
  return out;
}

/// Deserializes a payload into `message` as ObservationPubSubType::deserialize does. Throws
/// eprosima::fastcdr::exception::Exception (NotEnoughMemoryException for a short payload).
template <class Message>
void deserialize(std::vector<char>& payload, Message& message) {
  eprosima::fastcdr::FastBuffer buffer(payload.data(), payload.size());
  eprosima::fastcdr::Cdr deser(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  deser.read_encapsulation();
  message.deserialize(deser);
}

}  // namespace uap::fuzz
