// A ULog writer (docs/ulog.md): the self-describing binary log format of PX4, which PlotJuggler,
// Flight Review, pyulog and Foxglove read. Written from the format's specification: a 16-byte
// header, then messages of a 3-byte header (uint16 size of what follows, uint8 type) and a body,
// all little-endian:
//   'B' flag bits    uint8 compat[8], uint8 incompat[8], uint64 appended_offsets[3]; first message
//   'F' format       "name:type field;type field;..." (a data topic's first field is uint64_t timestamp)
//   'I' information  uint8 key_len, key "type name", value bytes
//   'P' parameter    as 'I', type int32_t or float
//   'A' subscription uint8 multi_id, uint16 msg_id, topic name
//   'D' data         uint16 msg_id, the topic's fields packed without padding, in format order
//   'L' logged text  uint8 level ('0'..'7', syslog order), uint64 timestamp, text
//   'O' dropout      uint16 duration in ms of what was lost
//   'S' sync         the 8-byte sync magic, for readers that resynchronise in a damaged file
// Each message is built whole in a fixed buffer, then handed to the sink in one write(): a sink
// that has no room drops whole messages, never half of one. No allocation, no exceptions.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string_view>

namespace windhover::ulog {

enum class MessageType : std::uint8_t {
  kFlagBits = 'B',
  kFormat = 'F',
  kInformation = 'I',
  kParameter = 'P',
  kAddLogged = 'A',
  kData = 'D',
  kLogging = 'L',
  kDropout = 'O',
  kSync = 'S',
};

inline constexpr std::array<std::uint8_t, 8> kFileMagic{0x55, 0x4C, 0x6F, 0x67, 0x01, 0x12, 0x35, 0x01};
inline constexpr std::array<std::uint8_t, 8> kSyncMagic{0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
inline constexpr std::size_t kMessageHeaderBytes = 3;
inline constexpr std::size_t kDropoutMessageBytes = kMessageHeaderBytes + 2;

// Logged-text levels, syslog's order, as ASCII digits.
enum class Level : std::uint8_t {
  kEmergency = '0',
  kAlert = '1',
  kCritical = '2',
  kError = '3',
  kWarning = '4',
  kNotice = '5',
  kInfo = '6',
  kDebug = '7',
};

// Where finished messages go (a file on Linux through a ring, a buffer in tests). write() takes
// one whole message or nothing and says which.
template <typename S>
concept ByteSink = requires(S& sink, std::span<const std::uint8_t> bytes) {
  { sink.write(bytes) } -> std::same_as<bool>;
};

// Bytes of one field type of a format, 0 when the type is not one of the format's.
[[nodiscard]] constexpr std::size_t type_bytes(std::string_view type) {
  if (type == "int8_t" || type == "uint8_t" || type == "bool" || type == "char") return 1;
  if (type == "int16_t" || type == "uint16_t") return 2;
  if (type == "int32_t" || type == "uint32_t" || type == "float") return 4;
  if (type == "int64_t" || type == "uint64_t" || type == "double") return 8;
  return 0;
}

// The packed size of a data message of the fields "type name;type name[n];..." (primitive types
// only), or 0 when the list is malformed or its first field is not "uint64_t timestamp" (which
// the specification requires of a data topic). constexpr, so that every topic checks its own
// packing at compile time (static_assert in firmware/log/topics.hpp).
[[nodiscard]] constexpr std::size_t fields_bytes(std::string_view fields) {
  std::size_t total = 0;
  bool first = true;
  while (!fields.empty()) {
    const std::size_t end = fields.find(';');
    if (end == std::string_view::npos) return 0;  // every field ends with ';'
    std::string_view field = fields.substr(0, end);
    fields.remove_prefix(end + 1);
    const std::size_t space = field.find(' ');
    if (space == std::string_view::npos || space == 0 || space + 1 == field.size()) return 0;
    std::string_view type = field.substr(0, space);
    const std::string_view name = field.substr(space + 1);
    std::size_t count = 1;
    if (const std::size_t open = type.find('['); open != std::string_view::npos) {
      if (type.back() != ']' || open + 2 >= type.size()) return 0;
      count = 0;
      for (char c : type.substr(open + 1, type.size() - open - 2)) {
        if (c < '0' || c > '9') return 0;
        count = count * 10 + static_cast<std::size_t>(c - '0');
      }
      type = type.substr(0, open);
    }
    const std::size_t bytes = type_bytes(type);
    if (bytes == 0 || count == 0) return 0;
    if (first && (type != "uint64_t" || count != 1 || name != "timestamp")) return 0;
    first = false;
    total += bytes * count;
  }
  return total;
}

// Little-endian packing of one data message's fields, in format order, into a fixed buffer.
template <std::size_t Capacity>
class Packer {
 public:
  template <typename T>
  requires(std::is_arithmetic_v<T>) Packer& put(T value) {
    static_assert(std::endian::native == std::endian::little, "ULog is little-endian; add a byte swap");
    if (size_ + sizeof(T) > Capacity) {
      overflow_ = true;
      return *this;
    }
    std::memcpy(bytes_.data() + size_, &value, sizeof(T));
    size_ += sizeof(T);
    return *this;
  }
  template <typename T, std::size_t N>
  Packer& put(const std::array<T, N>& values) {
    for (const T& v : values) put(v);
    return *this;
  }
  [[nodiscard]] std::span<const std::uint8_t> bytes() const { return {bytes_.data(), size_}; }
  [[nodiscard]] bool overflow() const { return overflow_; }

 private:
  std::array<std::uint8_t, Capacity> bytes_{};
  std::size_t size_{0};
  bool overflow_{false};
};

struct WriterCounters {
  std::uint64_t messages{0};
  std::uint64_t refused_by_sink{0};  // the sink had no room (it reports the dropout itself)
  std::uint64_t malformed{0};        // a call the writer refused: too long, unknown topic, wrong size
};

// Writes a ULog file's messages to a sink, in the specification's order: begin() (header, flag
// bits), then the definitions (info(), parameter(), add_topic() for up to MaxTopics formats),
// then begin_data() (one subscription per topic, msg_id its index), then data(), text(), sync().
// data() checks the payload's size against the topic's format.
template <ByteSink Sink, std::size_t MaxTopics = 32, std::size_t MaxMessageBytes = 1024>
class Writer {
 public:
  static constexpr std::size_t kMaxTopicName = 64;

  explicit Writer(Sink& sink) : sink_(sink) {}

  // The file header and the flag bits (no compatibility flags, no appended data).
  bool begin(std::uint64_t timestamp_us) {
    std::array<std::uint8_t, 16> header{};
    std::copy(kFileMagic.begin(), kFileMagic.end(), header.begin());
    std::memcpy(header.data() + 8, &timestamp_us, sizeof(timestamp_us));
    if (!sink_.write(header)) {
      ++counters_.refused_by_sink;
      return false;
    }
    start(MessageType::kFlagBits);
    for (int i = 0; i < 16; ++i) put_byte(0);
    for (int i = 0; i < 3; ++i) put(std::uint64_t{0});
    return finish();
  }

  // An information message: a string ("char[len] key"), or a number of one of the types.
  bool info(std::string_view name, std::string_view value) {
    return keyed(MessageType::kInformation, "char", name, value.size(), value);
  }
  bool info(std::string_view name, std::uint32_t value) {
    return keyed_number(MessageType::kInformation, "uint32_t", name, value);
  }
  bool info(std::string_view name, std::int32_t value) {
    return keyed_number(MessageType::kInformation, "int32_t", name, value);
  }
  bool info(std::string_view name, float value) {
    return keyed_number(MessageType::kInformation, "float", name, value);
  }
  // The parameter messages of the definitions section (ULog allows int32_t and float only).
  bool parameter(std::string_view name, std::int32_t value) {
    return keyed_number(MessageType::kParameter, "int32_t", name, value);
  }
  bool parameter(std::string_view name, float value) {
    return keyed_number(MessageType::kParameter, "float", name, value);
  }

  // Defines topic `name` with `fields` (a format message); returns its msg_id, or -1 when the
  // fields are malformed (fields_bytes() == 0), the name longer than kMaxTopicName, the table
  // full, the message too long, or the data section already begun. Every format must come before
  // the first subscription: the specification ends the definitions section there, and readers
  // (Foxglove's among them) refuse a subscription to a format they have not seen by then.
  int add_topic(std::string_view name, std::string_view fields) {
    const std::size_t bytes = fields_bytes(fields);
    if (in_data_ || bytes == 0 || name.size() > kMaxTopicName || topic_count_ == MaxTopics ||
        bytes + 2 + kMessageHeaderBytes > MaxMessageBytes) {
      ++counters_.malformed;
      return -1;
    }
    start(MessageType::kFormat);
    put_text(name);
    put_byte(':');
    put_text(fields);
    if (!finish()) return -1;
    Topic& t = topics_[topic_count_];
    std::copy(name.begin(), name.end(), t.name.begin());
    t.name_length = name.size();
    t.bytes = bytes;
    return static_cast<int>(topic_count_++);
  }

  // Ends the definitions: one subscription per topic (msg_id its index, multi_id 0). data()
  // takes messages from then on.
  bool begin_data() {
    if (in_data_) {
      ++counters_.malformed;
      return false;
    }
    in_data_ = true;
    bool ok = true;
    for (std::size_t id = 0; id < topic_count_; ++id) {
      start(MessageType::kAddLogged);
      put_byte(0);
      put(static_cast<std::uint16_t>(id));
      put_text({topics_[id].name.data(), topics_[id].name_length});
      ok = finish() && ok;
    }
    return ok;
  }

  // One sample of a topic: payload is its fields packed in format order (timestamp first).
  bool data(int msg_id, std::span<const std::uint8_t> payload) {
    if (!in_data_ || msg_id < 0 || static_cast<std::size_t>(msg_id) >= topic_count_ ||
        payload.size() != topics_[static_cast<std::size_t>(msg_id)].bytes) {
      ++counters_.malformed;
      return false;
    }
    start(MessageType::kData);
    put(static_cast<std::uint16_t>(msg_id));
    put_bytes(payload);
    return finish();
  }

  bool text(Level level, std::uint64_t timestamp_us, std::string_view message) {
    start(MessageType::kLogging);
    put_byte(static_cast<std::uint8_t>(level));
    put(timestamp_us);
    put_text(message);
    return finish();
  }

  bool sync() {
    start(MessageType::kSync);
    put_bytes(kSyncMagic);
    return finish();
  }

  [[nodiscard]] const WriterCounters& counters() const { return counters_; }

 private:
  template <typename T>
  bool keyed_number(MessageType type, std::string_view type_name, std::string_view name, T value) {
    std::array<std::uint8_t, sizeof(T)> bytes{};
    std::memcpy(bytes.data(), &value, sizeof(T));
    return keyed(type, type_name, name, 0, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  }

  // The key "type name" or "type[len] name" (len > 0 for strings), then the value's bytes.
  bool keyed(MessageType type, std::string_view type_name, std::string_view name, std::size_t len,
             std::string_view value) {
    std::array<char, 8> digits{};
    std::size_t n_digits = 0;
    bool string = type_name == "char";
    for (std::size_t v = len; string && (v > 0 || n_digits == 0); v /= 10)
      digits[n_digits++] = static_cast<char>('0' + v % 10);
    const std::size_t key_len = type_name.size() + (string ? n_digits + 2 : 0) + 1 + name.size();
    if (key_len > 255) {
      ++counters_.malformed;
      return false;
    }
    start(type);
    put_byte(static_cast<std::uint8_t>(key_len));
    put_text(type_name);
    if (string) {
      put_byte('[');
      while (n_digits > 0) put_byte(static_cast<std::uint8_t>(digits[--n_digits]));
      put_byte(']');
    }
    put_byte(' ');
    put_text(name);
    put_text(value);
    return finish();
  }

  void start(MessageType type) {
    size_ = kMessageHeaderBytes;
    overflow_ = false;
    buffer_[2] = static_cast<std::uint8_t>(type);
  }
  void put_byte(std::uint8_t b) {
    if (size_ == MaxMessageBytes) {
      overflow_ = true;
      return;
    }
    buffer_[size_++] = b;
  }
  void put_bytes(std::span<const std::uint8_t> bytes) {
    for (std::uint8_t b : bytes) put_byte(b);
  }
  void put_text(std::string_view text) {
    for (char c : text) put_byte(static_cast<std::uint8_t>(c));
  }
  template <typename T>
  void put(T value) {
    std::array<std::uint8_t, sizeof(T)> bytes{};
    std::memcpy(bytes.data(), &value, sizeof(T));
    put_bytes(bytes);
  }
  bool finish() {
    if (overflow_) {
      ++counters_.malformed;
      return false;
    }
    const auto body = static_cast<std::uint16_t>(size_ - kMessageHeaderBytes);
    std::memcpy(buffer_.data(), &body, sizeof(body));
    if (!sink_.write({buffer_.data(), size_})) {
      ++counters_.refused_by_sink;
      return false;
    }
    ++counters_.messages;
    return true;
  }

  Sink& sink_;
  std::array<std::uint8_t, MaxMessageBytes> buffer_{};
  std::size_t size_{0};
  bool overflow_{false};
  struct Topic {
    std::array<char, kMaxTopicName> name{};
    std::size_t name_length{0};
    std::size_t bytes{0};  // the packed size of a data message's fields
  };
  std::array<Topic, MaxTopics> topics_{};
  std::size_t topic_count_{0};
  bool in_data_{false};
  WriterCounters counters_{};
};

// The dropout message a sink writes when it could take messages again after dropping some: how
// long (ms, at most 65535) the file has a gap.
[[nodiscard]] inline std::array<std::uint8_t, kDropoutMessageBytes> dropout_message(std::uint64_t duration_ms) {
  const auto ms = static_cast<std::uint16_t>(std::min<std::uint64_t>(duration_ms, 0xFFFF));
  std::array<std::uint8_t, kDropoutMessageBytes> m{};
  m[0] = 2;
  m[1] = 0;
  m[2] = static_cast<std::uint8_t>(MessageType::kDropout);
  std::memcpy(m.data() + 3, &ms, sizeof(ms));
  return m;
}

}  // namespace windhover::ulog
