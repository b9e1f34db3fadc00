// Host side of the ib2c serial link, protocol version 3 (docs/serial-protocol.md), header-only
// C++17 without allocation after setup: CRC-32, COBS, frames, the sequence window, the
// identity's name table, and the binding of a controller's inputs and outputs to it. The
// generated `serial_main.cpp` uses it; the reference firmware is the other end.
#ifndef IB2C_SERIAL_LINK_HPP
#define IB2C_SERIAL_LINK_HPP

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace ib2c {
namespace serial {

constexpr std::uint8_t kVersion = 3;
constexpr std::uint8_t kHello = 0x01, kIdentity = 0x02, kCommand = 0x10, kReadings = 0x20,
                       kHeartbeat = 0x30, kEstop = 0x31;
constexpr std::uint8_t kFlagEstop = 1;
constexpr std::uint8_t kEndOfRun = 1, kHostFault = 2, kLinkLost = 4;
constexpr std::size_t kMaxPayload = 1019;
constexpr std::size_t kMaxRaw = 3 + kMaxPayload + 4;
constexpr std::size_t kMaxWire = kMaxRaw + kMaxRaw / 254 + 2;  // with the delimiter

// CRC-32/ISO-HDLC (zlib's crc32): check value crc32("123456789") = 0xCBF43926.
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t length) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t k = 0; k < length; ++k) {
    crc ^= data[k];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

inline void put_u16(std::uint8_t* at, std::uint16_t value) {
  at[0] = static_cast<std::uint8_t>(value);
  at[1] = static_cast<std::uint8_t>(value >> 8);
}

inline void put_u32(std::uint8_t* at, std::uint32_t value) {
  for (int k = 0; k < 4; ++k) at[k] = static_cast<std::uint8_t>(value >> (8 * k));
}

inline std::uint16_t get_u16(const std::uint8_t* at) {
  return static_cast<std::uint16_t>(at[0] | (at[1] << 8));
}

inline std::uint32_t get_u32(const std::uint8_t* at) {
  return static_cast<std::uint32_t>(at[0]) | (static_cast<std::uint32_t>(at[1]) << 8) |
         (static_cast<std::uint32_t>(at[2]) << 16) | (static_cast<std::uint32_t>(at[3]) << 24);
}

inline std::uint64_t get_u64(const std::uint8_t* at) {
  return static_cast<std::uint64_t>(get_u32(at)) |
         (static_cast<std::uint64_t>(get_u32(at + 4)) << 32);
}

// Bytes of a field of `type` (its struct letter), 0 for an unknown letter.
inline std::size_t type_size(char type) {
  switch (type) {
    case 'B': case 'b': return 1;
    case 'H': case 'h': return 2;
    case 'I': case 'i': case 'f': return 4;
    case 'd': return 8;
    default: return 0;
  }
}

// The value of a little-endian field of `type` at `at`.
inline double get_value(const std::uint8_t* at, char type) {
  switch (type) {
    case 'B': return at[0];
    case 'b': return static_cast<std::int8_t>(at[0]);
    case 'H': return get_u16(at);
    case 'h': return static_cast<std::int16_t>(get_u16(at));
    case 'I': return get_u32(at);
    case 'i': return static_cast<std::int32_t>(get_u32(at));
    case 'f': {
      const std::uint32_t bits = get_u32(at);
      float value;
      std::memcpy(&value, &bits, 4);
      return value;
    }
    default: {
      const std::uint64_t bits = get_u64(at);
      double value;
      std::memcpy(&value, &bits, 8);
      return value;
    }
  }
}

// Write `value` as a command field of `type` ('f' or 'd') at `at`.
inline void put_real(std::uint8_t* at, char type, double value) {
  if (type == 'f') {
    const float single = static_cast<float>(value);
    std::uint32_t bits;
    std::memcpy(&bits, &single, 4);
    put_u32(at, bits);
    return;
  }
  std::uint64_t bits;
  std::memcpy(&bits, &value, 8);
  put_u32(at, static_cast<std::uint32_t>(bits));
  put_u32(at + 4, static_cast<std::uint32_t>(bits >> 32));
}

inline std::size_t cobs_encode(const std::uint8_t* input, std::size_t length,
                               std::uint8_t* output) {
  std::size_t code_at = 0, out = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < length; ++i) {
    if (input[i] == 0) {
      output[code_at] = code;
      code_at = out++;
      code = 1;
      continue;
    }
    output[out++] = input[i];
    if (++code == 0xFF && i + 1 < length) {
      output[code_at] = code;
      code_at = out++;
      code = 1;
    }
  }
  output[code_at] = code;
  return out;
}

// Decoded length, or -1 on a COBS error or an output longer than `capacity`.
inline long cobs_decode(const std::uint8_t* input, std::size_t length, std::uint8_t* output,
                        std::size_t capacity) {
  std::size_t in = 0, out = 0;
  while (in < length) {
    const std::uint8_t code = input[in++];
    if (code == 0 || in + code - 1u > length || out + code > capacity + 1u) return -1;
    for (std::uint8_t k = 1; k < code; ++k) output[out++] = input[in++];
    if (code < 0xFF && in < length) {
      if (out >= capacity) return -1;
      output[out++] = 0;
    }
  }
  return static_cast<long>(out);
}

// A frame on the wire in `out` (at least kMaxWire bytes, plus one when `resync`); its length.
inline std::size_t encode_frame(std::uint8_t kind, std::uint16_t sequence,
                                const std::uint8_t* payload, std::size_t length,
                                std::uint8_t* out, bool resync = false) {
  std::uint8_t raw[kMaxRaw];
  raw[0] = kind;
  put_u16(raw + 1, sequence);
  std::memcpy(raw + 3, payload, length);
  put_u32(raw + 3 + length, crc32(raw, 3 + length));
  std::size_t at = 0;
  if (resync) out[at++] = 0;  // ends whatever a reboot left on the line
  at += cobs_encode(raw, 3 + length + 4, out + at);
  out[at++] = 0;
  return at;
}

struct Frame {
  std::uint8_t kind = 0;
  std::uint16_t sequence = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t length = 0;
};

// Cuts the received bytes at 0x00 into checked frames and counts what it rejects.
class FrameDecoder {
 public:
  std::uint32_t framing = 0, crc = 0;

  // Add one byte; true when it completed a valid frame, then in `frame` (valid until the next
  // call).
  bool feed(std::uint8_t byte, Frame& frame) {
    if (byte != 0) {
      if (skipping_) return false;
      if (length_ >= sizeof buffer_) {
        ++framing;
        skipping_ = true;
        length_ = 0;
        return false;
      }
      buffer_[length_++] = byte;
      return false;
    }
    const std::size_t encoded = length_;
    const bool skipped = skipping_;
    skipping_ = false;
    length_ = 0;
    if (skipped || encoded == 0) return false;
    const long decoded = cobs_decode(buffer_, encoded, raw_, sizeof raw_);
    if (decoded < 7) {
      ++framing;
      return false;
    }
    const std::size_t size = static_cast<std::size_t>(decoded);
    if (crc32(raw_, size - 4) != get_u32(raw_ + size - 4)) {
      ++crc;
      return false;
    }
    frame.kind = raw_[0];
    frame.sequence = get_u16(raw_ + 1);
    frame.payload = raw_ + 3;
    frame.length = size - 7;
    return true;
  }

 private:
  std::uint8_t buffer_[kMaxWire];
  std::uint8_t raw_[kMaxRaw];
  std::size_t length_ = 0;
  bool skipping_ = false;
};

// The receiver's 64-frame window over one sender's sequence numbers: only new frames count.
class SequenceWindow {
 public:
  std::int64_t lost = 0;
  std::uint32_t duplicates = 0, late = 0, stale = 0;

  void reset() { valid_ = false; }

  bool is_new(std::uint16_t sequence) {
    if (!valid_) {
      valid_ = true;
      highest_ = sequence;
      seen_ = 1;
      span_ = 1;
      return true;
    }
    const std::uint16_t ahead = static_cast<std::uint16_t>(sequence - highest_);
    if (ahead != 0 && ahead < 32768u) {
      lost += ahead - 1;
      seen_ = ahead >= 64 ? 1u : ((seen_ << ahead) | 1u);
      highest_ = sequence;
      span_ = span_ + ahead > 64u ? 64u : span_ + ahead;
      return true;
    }
    const std::uint16_t behind = static_cast<std::uint16_t>(highest_ - sequence);
    if (behind >= span_) {
      ++stale;
    } else if ((seen_ >> behind) & 1u) {
      ++duplicates;
    } else {
      seen_ |= std::uint64_t{1} << behind;
      --lost;
      ++late;
    }
    return false;
  }

 private:
  bool valid_ = false;
  std::uint16_t highest_ = 0;
  std::uint32_t span_ = 0;
  std::uint64_t seen_ = 0;
};

struct Field {
  char type = 0;
  std::uint16_t count = 1;
  std::string name;
};

struct Identity {
  unsigned version = 0;
  std::size_t max_payload = 0;
  std::string robot;
  std::vector<Field> commands, readings;
};

// Decode an IDENTITY payload; false with `error` set when it is malformed.
inline bool decode_identity(const std::uint8_t* payload, std::size_t length, Identity& identity,
                            std::string& error) {
  std::size_t at = 0;
  auto take = [&](std::size_t count) {
    const bool fits = at + count <= length;
    if (!fits) error = "IDENTITY ends early";
    return fits;
  };
  auto name = [&](std::string& out) {
    if (!take(1)) return false;
    const std::size_t size = payload[at++];
    if (!take(size)) return false;
    out.assign(reinterpret_cast<const char*>(payload + at), size);
    at += size;
    for (char c : out) {
      if (c < 33 || c > 126) {
        error = "IDENTITY has a non-printable name";
        return false;
      }
    }
    if (out.empty()) error = "IDENTITY has an empty name";
    return !out.empty();
  };
  if (!take(3)) return false;
  identity.version = payload[0];
  identity.max_payload = get_u16(payload + 1);
  at = 3;
  if (identity.version != kVersion) return true;  // the caller refuses the version
  if (!name(identity.robot) || !take(2)) return false;
  const std::size_t command_count = payload[at], reading_count = payload[at + 1];
  at += 2;
  for (std::size_t k = 0; k < command_count + reading_count; ++k) {
    Field field;
    if (!take(3)) return false;
    field.type = static_cast<char>(payload[at]);
    field.count = get_u16(payload + at + 1);
    at += 3;
    if (type_size(field.type) == 0 || field.count == 0) {
      error = "IDENTITY has a field of an unknown type or no elements";
      return false;
    }
    if (!name(field.name)) return false;
    (k < command_count ? identity.commands : identity.readings).push_back(field);
  }
  if (at != length) {
    error = "IDENTITY has trailing bytes";
    return false;
  }
  return true;
}

// Where each controller input comes from in a READINGS payload and where each command goes
// in a COMMAND payload.
struct Binding {
  std::vector<std::size_t> input_offset;  // per input element: byte offset in READINGS
  std::vector<char> input_type;
  std::vector<std::size_t> input_field;   // per input element: its reading's index
  std::vector<std::size_t> command_output;  // per command: the controller output it sends
  std::vector<std::size_t> command_offset;
  std::vector<char> command_type;
  std::size_t readings_size = 4;  // the t_ms stamp first
  std::size_t command_size = 0;
};

namespace detail {

// `name` of an input element `NAME[k]` split into NAME and k (k = -1 for a scalar).
inline void split_element(const std::string& column, std::string& base, long& element) {
  element = -1;
  base = column;
  const std::size_t open = column.rfind('[');
  if (open == std::string::npos || column.back() != ']') return;
  base = column.substr(0, open);
  element = std::strtol(column.c_str() + open + 1, nullptr, 10);
}

inline void append(std::string& list, const std::string& item) {
  list += (list.empty() ? "" : ", ") + item;
}

}  // namespace detail

// Bind the controller's input elements and outputs to the robot's table: an input `NAME` reads
// the scalar reading `NAME`, a vector input `NAME` of n elements the reading `NAME` of n
// elements; every command is the output of its name and every output a command. False with
// `error` naming every difference.
inline bool bind(const Identity& identity, const std::vector<std::string>& inputs,
                 const std::vector<std::string>& outputs, Binding& binding, std::string& error) {
  std::vector<std::size_t> offsets;
  for (const Field& field : identity.readings) {
    offsets.push_back(binding.readings_size);
    binding.readings_size += type_size(field.type) * field.count;
  }
  std::string missing, counts, unbound, absent;
  // The elements of a vector input are consecutive columns NAME[0], NAME[1], ...
  for (std::size_t k = 0; k < inputs.size();) {
    std::string base, next;
    long element, next_element;
    detail::split_element(inputs[k], base, element);
    std::size_t elements = 1;
    while (element >= 0 && k + elements < inputs.size()) {
      detail::split_element(inputs[k + elements], next, next_element);
      if (next != base) break;
      ++elements;
    }
    std::size_t found = identity.readings.size();
    for (std::size_t r = 0; r < identity.readings.size(); ++r) {
      if (identity.readings[r].name == base) found = r;
    }
    if (found == identity.readings.size()) {
      detail::append(missing, base);
    } else if (identity.readings[found].count != elements) {
      detail::append(counts, base + " has " + std::to_string(identity.readings[found].count) +
                                 " elements, the input " + std::to_string(elements));
    } else {
      const Field& field = identity.readings[found];
      for (std::size_t e = 0; e < elements; ++e) {
        binding.input_offset.push_back(offsets[found] + e * type_size(field.type));
        binding.input_type.push_back(field.type);
        binding.input_field.push_back(found);
      }
    }
    k += elements;
  }
  std::vector<bool> used(outputs.size(), false);
  for (const Field& command : identity.commands) {
    std::size_t found = outputs.size();
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      if (outputs[o] == command.name) found = o;
    }
    if (found == outputs.size() || (command.type != 'f' && command.type != 'd') ||
        command.count != 1) {
      detail::append(absent, command.name);
      continue;
    }
    used[found] = true;
    binding.command_output.push_back(found);
    binding.command_offset.push_back(binding.command_size);
    binding.command_type.push_back(command.type);
    binding.command_size += type_size(command.type);
  }
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    if (!used[o]) detail::append(unbound, outputs[o]);
  }
  error.clear();
  if (!missing.empty()) detail::append(error, "inputs without a reading: " + missing);
  if (!counts.empty()) detail::append(error, "reading " + counts);
  if (!absent.empty()) detail::append(error, "commands without a float output: " + absent);
  if (!unbound.empty()) detail::append(error, "outputs that are not commands: " + unbound);
  if (error.empty() && (binding.command_size > identity.max_payload ||
                        binding.readings_size > kMaxPayload)) {
    error = "the tables do not fit the robot's frames";
  }
  return error.empty();
}

}  // namespace serial
}  // namespace ib2c

#endif  // IB2C_SERIAL_LINK_HPP
