// controllers::genome exchange — networks as bytes, split into chunks that fit
// a range-and-bearing device's payload, and put together again on the
// receiving robot (docs/swarm-evolution.md, "On the wire"). No simulator types:
// the same code runs wherever the SDK's Robot has a range-and-bearing device.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ann/rtnn.h"
#include "annevo/state_io.h"

namespace controllers {

// What one robot tells another: a network, the fitness its sender measured
// for it, and the sender's evaluations so far.
struct ExchangedNetwork {
  ann::RTNN net;
  double fitness = 0.0;
  std::uint32_t age = 0;
};

// The message: fitness (IEEE double), age (u32), inputs, outputs (u8 each),
// hidden count, link count (u16 each); per output neuron its activation (u8)
// and threshold (f32); per hidden neuron its id (u32), activation, threshold;
// per link the source and target as positions in that neuron order (u16 each)
// and the weight (f32). Little-endian. Weights and thresholds travel as 32-bit
// floats (as a microcontroller would keep them).
std::vector<std::uint8_t> encodeExchange(const ExchangedNetwork& message);
// nullopt for bytes that are not such a message, or whose network breaks the
// RTNN invariants.
std::optional<ExchangedNetwork> decodeExchange(std::span<const std::uint8_t> bytes);

// A chunk = 6 header bytes + data: chunk count (1..255; 0 = an idle packet),
// chunk index, message sequence number, sender id, CRC-16 of the whole message
// (2 bytes). The rest of the device's payload carries the frame: the
// message's length (u16), then the message.
constexpr std::size_t kChunkHeader = 6;

// CRC-16/CCITT-FALSE of `bytes`.
std::uint16_t crc16(std::span<const std::uint8_t> bytes);
// The sender id of a robot name (a byte of its FNV-1a hash).
std::uint8_t senderId(const std::string& robotName);

// The chunks of `message` for a device of `payloadBytes` bytes per tick;
// empty if the message needs more than 255 chunks or the payload has no
// room beyond the header.
std::vector<std::vector<std::uint8_t>> chunkMessage(std::span<const std::uint8_t> message, std::size_t payloadBytes,
                                                    std::uint8_t sequence, std::uint8_t sender);

// Puts chunks together per sender. A message is complete when its chunks
// arrived on consecutive packets in order with the same sequence, sender id
// and CRC, and the CRC matches; a chunk missing (lost, out of range, out of
// sight) drops the message being assembled.
class Reassembler {
 public:
  // One packet heard from `sender`; returns a complete message's bytes.
  std::optional<std::vector<std::uint8_t>> add(const std::string& sender, std::span<const std::uint8_t> packet);
  // Tells the reassembler that no packet came from the senders not in
  // `heard` this tick (a gap drops their messages).
  void endTick(const std::vector<std::string>& heard);
  std::uint64_t dropped() const { return dropped_; }
  // Checkpoints: the messages being put together and the drop counter.
  void saveState(annevo::StateWriter& out) const;
  void loadState(annevo::StateReader& in);

 private:
  struct Partial {
    std::uint8_t count = 0, next = 0, sequence = 0, sender = 0;
    std::uint16_t crc = 0;
    std::vector<std::uint8_t> bytes;
  };
  std::map<std::string, Partial> partial_;
  std::uint64_t dropped_ = 0;
};

}  // namespace controllers
