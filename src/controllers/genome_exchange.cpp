// Networks over a range-and-bearing device (include/controllers/genome_exchange.h).
#include "controllers/genome_exchange.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

namespace controllers {

namespace {

class Writer {
 public:
  void u8(std::uint8_t v) { out.push_back(v); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void f32(double v) { u32(std::bit_cast<std::uint32_t>(static_cast<float>(v))); }
  void f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }
  std::vector<std::uint8_t> out;

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> b) : bytes_(b) {}
  bool ok() const { return ok_; }
  bool atEnd() const { return pos_ == bytes_.size(); }
  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  double f32() { return static_cast<double>(std::bit_cast<float>(u32())); }
  double f64() { return std::bit_cast<double>(get(8)); }

 private:
  std::uint64_t get(int n) {
    if (pos_ + static_cast<std::size_t>(n) > bytes_.size()) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(bytes_[pos_++]) << (8 * i);
    return v;
  }
  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

std::optional<ann::Activation> activationOf(std::uint8_t code) {
  if (code > static_cast<std::uint8_t>(ann::Activation::Tanh)) return std::nullopt;
  return static_cast<ann::Activation>(code);
}

}  // namespace

std::vector<std::uint8_t> encodeExchange(const ExchangedNetwork& m) {
  const ann::RTNN& net = m.net;
  Writer w;
  w.f64(m.fitness);
  w.u32(m.age);
  w.u8(static_cast<std::uint8_t>(net.incount()));
  w.u8(static_cast<std::uint8_t>(net.outcount()));
  w.u16(static_cast<std::uint16_t>(net.hiddencount()));
  w.u16(static_cast<std::uint16_t>(net.linkcount()));
  std::unordered_map<int, std::uint16_t> position;
  const std::vector<ann::Neuron>& neurons = net.neurons();
  for (std::size_t i = 0; i < neurons.size(); ++i) {
    position[neurons[i].id] = static_cast<std::uint16_t>(i);
    if (neurons[i].type == ann::NeuronType::Input) continue;
    if (neurons[i].type == ann::NeuronType::Hidden) w.u32(static_cast<std::uint32_t>(neurons[i].id));
    w.u8(static_cast<std::uint8_t>(neurons[i].activation));
    w.f32(neurons[i].theta);
  }
  for (const ann::Link& l : net.links()) {
    w.u16(position.at(l.from));
    w.u16(position.at(l.to));
    w.f32(l.weight);
  }
  return w.out;
}

std::optional<ExchangedNetwork> decodeExchange(std::span<const std::uint8_t> bytes) {
  Reader r(bytes);
  ExchangedNetwork m;
  m.fitness = r.f64();
  m.age = r.u32();
  const std::size_t in = r.u8(), out = r.u8(), hidden = r.u16(), links = r.u16();
  if (!r.ok() || !std::isfinite(m.fitness) || out == 0) return std::nullopt;
  std::vector<ann::Activation> outAct(out);
  std::vector<double> outTheta(out);
  for (std::size_t o = 0; o < out; ++o) {
    const std::optional<ann::Activation> a = activationOf(r.u8());
    outTheta[o] = r.f32();
    if (!a) return std::nullopt;
    outAct[o] = *a;
  }
  ann::RTNN net(in, out, outAct.front());
  std::vector<int> ids;
  for (std::size_t i = 0; i < in + out; ++i) ids.push_back(static_cast<int>(i));
  for (std::size_t o = 0; o < out; ++o) {
    net.setActivation(static_cast<int>(in + o), outAct[o]);
    if (!std::isfinite(outTheta[o])) return std::nullopt;
    net.setTheta(static_cast<int>(in + o), outTheta[o]);
  }
  for (std::size_t h = 0; h < hidden; ++h) {
    const std::uint32_t id = r.u32();
    const std::optional<ann::Activation> a = activationOf(r.u8());
    const double theta = r.f32();
    if (!r.ok() || !a || !std::isfinite(theta) || id < in + out ||
        id > static_cast<std::uint32_t>(std::numeric_limits<int>::max() - 1) || net.hasNeuron(static_cast<int>(id)))
      return std::nullopt;
    ids.push_back(net.addHiddenNeuron(*a, theta, static_cast<int>(id)));
  }
  for (std::size_t k = 0; k < links; ++k) {
    const std::size_t from = r.u16(), to = r.u16();
    const double w = r.f32();
    if (!r.ok() || from >= ids.size() || to >= ids.size() || !std::isfinite(w)) return std::nullopt;
    if (!net.canLink(ids[from], ids[to]) || net.hasLink(ids[from], ids[to])) return std::nullopt;
    net.addLink(ids[from], ids[to], w);
  }
  if (!r.ok() || !r.atEnd() || !net.checkInvariants().empty()) return std::nullopt;
  m.net = std::move(net);
  return m;
}

std::uint16_t crc16(std::span<const std::uint8_t> bytes) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : bytes) {
    crc ^= static_cast<std::uint16_t>(b << 8);
    for (int i = 0; i < 8; ++i) crc = static_cast<std::uint16_t>(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

std::uint8_t senderId(const std::string& robotName) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : robotName) h = (h ^ c) * 16777619u;
  return static_cast<std::uint8_t>(h ^ (h >> 8) ^ (h >> 16) ^ (h >> 24));
}

std::vector<std::vector<std::uint8_t>> chunkMessage(std::span<const std::uint8_t> message, std::size_t payloadBytes,
                                                    std::uint8_t sequence, std::uint8_t sender) {
  if (payloadBytes <= kChunkHeader || message.empty() || message.size() > 0xFFFF) return {};
  // The frame: the message's length (u16), then the message.
  std::vector<std::uint8_t> frame = {static_cast<std::uint8_t>(message.size() & 0xFF),
                                     static_cast<std::uint8_t>(message.size() >> 8)};
  frame.insert(frame.end(), message.begin(), message.end());
  const std::size_t room = payloadBytes - kChunkHeader;
  const std::size_t count = (frame.size() + room - 1) / room;
  if (count > 255) return {};
  const std::uint16_t crc = crc16(message);
  std::vector<std::vector<std::uint8_t>> chunks;
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<std::uint8_t> c = {static_cast<std::uint8_t>(count), static_cast<std::uint8_t>(k), sequence, sender,
                                   static_cast<std::uint8_t>(crc & 0xFF), static_cast<std::uint8_t>(crc >> 8)};
    const std::size_t begin = k * room, end = std::min(frame.size(), begin + room);
    c.insert(c.end(), frame.begin() + static_cast<std::ptrdiff_t>(begin),
             frame.begin() + static_cast<std::ptrdiff_t>(end));
    chunks.push_back(std::move(c));
  }
  return chunks;
}

std::optional<std::vector<std::uint8_t>> Reassembler::add(const std::string& sender,
                                                          std::span<const std::uint8_t> packet) {
  auto it = partial_.find(sender);
  const auto drop = [&] {
    if (it != partial_.end()) {
      partial_.erase(it);
      ++dropped_;
    }
    return std::nullopt;
  };
  // An idle packet, a packet too short for a chunk, or another sender's id.
  if (packet.size() <= kChunkHeader || packet[0] == 0 || packet[1] >= packet[0] || packet[3] != senderId(sender))
    return drop();
  const std::uint8_t count = packet[0], index = packet[1], sequence = packet[2];
  const std::uint16_t crc = static_cast<std::uint16_t>(packet[4] | (packet[5] << 8));
  if (index == 0) {
    drop();
    it = partial_.insert_or_assign(sender, Partial{count, 0, sequence, packet[3], crc, {}}).first;
  } else if (it == partial_.end()) {
    return std::nullopt;  // the start of this message was not heard
  } else if (it->second.sequence != sequence || it->second.count != count || it->second.crc != crc ||
             index != it->second.next) {
    return drop();
  }
  Partial& p = it->second;
  p.bytes.insert(p.bytes.end(), packet.begin() + kChunkHeader, packet.end());
  if (++p.next < p.count) return std::nullopt;
  std::vector<std::uint8_t> frame = std::move(p.bytes);
  partial_.erase(it);
  const std::size_t length = frame.size() >= 2 ? static_cast<std::size_t>(frame[0] | (frame[1] << 8)) : 0;
  if (frame.size() < 2 + length || crc16(std::span(frame).subspan(2, length)) != crc) {
    ++dropped_;
    return std::nullopt;
  }
  return std::vector<std::uint8_t>(frame.begin() + 2, frame.begin() + 2 + static_cast<std::ptrdiff_t>(length));
}

void Reassembler::endTick(const std::vector<std::string>& heard) {
  for (auto it = partial_.begin(); it != partial_.end();) {
    if (std::find(heard.begin(), heard.end(), it->first) == heard.end()) {
      it = partial_.erase(it);
      ++dropped_;
    } else {
      ++it;
    }
  }
}

void Reassembler::saveState(annevo::StateWriter& out) const {
  out.tag("reassembler");
  out.count(partial_.size());
  for (const auto& [sender, p] : partial_) {
    out.str(sender);
    for (std::uint8_t b : {p.count, p.next, p.sequence, p.sender}) out.u64(b);
    out.u64(p.crc);
    out.str(std::string_view(reinterpret_cast<const char*>(p.bytes.data()), p.bytes.size()));
  }
  out.u64(dropped_);
}

void Reassembler::loadState(annevo::StateReader& in) {
  in.tag("reassembler");
  partial_.clear();
  const std::size_t n = in.count(1u << 16);
  for (std::size_t i = 0; i < n; ++i) {
    const std::string sender = in.str();
    Partial p;
    for (std::uint8_t* b : {&p.count, &p.next, &p.sequence, &p.sender}) {
      const std::size_t at = in.position();
      const std::uint64_t v = in.u64();
      if (v > 255) in.failAt(at, "a byte (0-255) of a partly received network", std::to_string(v));
      *b = static_cast<std::uint8_t>(v);
    }
    const std::size_t at = in.position();
    const std::uint64_t crc = in.u64();
    if (crc > 0xffff) in.failAt(at, "a CRC-16 (0-65535)", std::to_string(crc));
    p.crc = static_cast<std::uint16_t>(crc);
    const std::string bytes = in.str();
    p.bytes.assign(bytes.begin(), bytes.end());
    partial_[sender] = std::move(p);
  }
  dropped_ = in.u64();
}

}  // namespace controllers
