// Raw (serialized) publish / subscribe and discovery: the part of the transport that tools
// need (dvpf_topic now, record / replay later). Vendor neutral; each backend implements it
// (Participant::create_raw_writer / create_raw_reader / discovered_endpoints / decode_raw /
// encode_raw; the in-process transport has none and throws TransportError).
//
// Bytes: a raw sample is exactly what travels on the wire, the 4-byte CDR encapsulation header
// (00 01 00 00: plain CDR little endian, XCDR1, what both vendors send for DVPF's @final
// types) followed by the CDR body. Both vendors produce the same bytes for the same message,
// so one recording format serves both (../shared/notes/DDS_NOTES.md).
//
// Types: raw readers and writers are matched by type NAME (from discovery, e.g.
// "dvpf_msgs::PoseStamped"). Fast DDS handles any name (an opaque type); the Cyclone backend
// needs the name to be a DVPF type (it uses the compiled type's serializer for the bytes:
// samples are never decoded, only copied) and throws TransportError otherwise.
// decode_raw / encode_raw turn bytes into the neutral structs with the vendor's generated code.
//
// Discovery: every endpoint the participant has discovered (writers and readers of all
// participants on the domain, this process included): topic, type name, the QoS offered
// (writers) or requested (readers) as far as DDS discovery carries it (reliability, durability,
// deadline; history depth is not sent in discovery: -1), GUIDs and the vendor of the
// participant that owns it.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "dvpf/msg/fields.hpp"
#include "dvpf/transport/qos.hpp"

namespace dvpf::transport {

/// One serialized sample: encapsulation header + CDR body, with its times.
struct RawSample {
  std::vector<std::uint8_t> bytes;
  std::int64_t source_timestamp_ns = 0;  ///< the writer's source timestamp (0: not known)
  std::int64_t received_ns = 0;          ///< system clock when the reader took it
};

class RawWriter {
 public:
  virtual ~RawWriter() = default;
  /// Writes serialized bytes (with the encapsulation header). False when the middleware
  /// refused them (bad header, queue full).
  virtual bool write(std::span<const std::uint8_t> bytes) = 0;
  virtual int matched() const = 0;
  /// Blocks until every matched reliable reader has acknowledged every sample written so far,
  /// or `timeout` passed (the vendor's wait_for_acknowledgments). True when all were
  /// acknowledged. A writer that is about to be destroyed (a player at the end of a bag) calls
  /// it so the last samples are not lost with the process.
  virtual bool wait_for_acknowledgments(Duration timeout) = 0;
};

class RawReader {
 public:
  virtual ~RawReader() = default;
  /// The next sample, or nullopt when none is waiting. Never blocks.
  virtual std::optional<RawSample> take() = 0;
  virtual int matched() const = 0;
  /// Waits up to `timeout` for a sample (polls take() every millisecond).
  std::optional<RawSample> wait_take(Duration timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (auto s = take()) return s;
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
};

/// One discovered writer or reader.
struct EndpointInfo {
  std::string topic;
  std::string type_name;
  bool is_writer = true;
  /// Offered (writer) or requested (reader) QoS; depth -1: not carried by discovery.
  Qos qos;
  std::string guid;              ///< 16 bytes, hex "xxxxxxxx.xxxxxxxx.xxxxxxxx.xxxxxxxx"
  std::string participant_guid;  ///< prefix + participant entity id, same format
  /// "cyclonedds", "fastdds", or "vendor 0xVVVV" (from the RTPS vendor id of the participant
  /// when the backend knows it, else from the GUID prefix).
  std::string vendor;
  bool operator==(const EndpointInfo&) const = default;
};

/// The DVPF message kind of an on-wire type name ("dvpf_msgs::PoseStamped"), if it is one.
inline std::optional<msg::MsgKind> kind_of_type_name(std::string_view type_name) {
#define DVPF_RAW_KIND_OF(T) \
  if (type_name == msg::MsgTraits<msg::T>::name) return msg::MsgKind::k##T;
  DVPF_MSG_TOPIC_TYPES(DVPF_RAW_KIND_OF)
#undef DVPF_RAW_KIND_OF
  return std::nullopt;
}

/// True when a reader with QoS `reader` matches a writer offering `writer` (DDS request /
/// offered rules for reliability, durability and deadline).
inline bool qos_compatible(const Qos& writer, const Qos& reader) {
  if (reader.reliability == Reliability::kReliable &&
      writer.reliability != Reliability::kReliable) {
    return false;
  }
  if (reader.durability == Durability::kTransientLocal &&
      writer.durability != Durability::kTransientLocal) {
    return false;
  }
  const bool reader_deadline = reader.deadline > Duration::zero();
  const bool writer_deadline = writer.deadline > Duration::zero();
  if (reader_deadline && (!writer_deadline || writer.deadline > reader.deadline)) return false;
  return true;
}

}  // namespace dvpf::transport
