// The ULog writer byte for byte against the format's specification (docs/ulog.md): the header,
// each message type's layout, the topic table and its size checks, refusals counted.
#include "firmware/log/ulog.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace windhover::ulog {
namespace {

struct VectorSink {
  std::vector<std::vector<std::uint8_t>> messages;
  bool accept{true};
  bool write(std::span<const std::uint8_t> bytes) {
    if (!accept) return false;
    messages.emplace_back(bytes.begin(), bytes.end());
    return true;
  }
};
static_assert(ByteSink<VectorSink>);

std::vector<std::uint8_t> bytes_of(std::string_view s) { return {s.begin(), s.end()}; }

// The 3-byte header of a message with `body` bytes of `type`, then the body.
std::vector<std::uint8_t> message(char type, const std::vector<std::uint8_t>& body) {
  std::vector<std::uint8_t> m;
  m.reserve(3 + body.size());
  m.push_back(static_cast<std::uint8_t>(body.size() & 0xFF));
  m.push_back(static_cast<std::uint8_t>(body.size() >> 8));
  m.push_back(static_cast<std::uint8_t>(type));
  for (std::uint8_t b : body) m.push_back(b);  // (not insert(): gcc 12 warns falsely on it)
  return m;
}

template <typename T>
std::vector<std::uint8_t> le(T v) {
  std::vector<std::uint8_t> b(sizeof(T));
  std::memcpy(b.data(), &v, sizeof(T));
  return b;
}

std::vector<std::uint8_t> cat(std::initializer_list<std::vector<std::uint8_t>> parts) {
  std::vector<std::uint8_t> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

static_assert(fields_bytes("uint64_t timestamp;") == 8);
static_assert(fields_bytes("uint64_t timestamp;float[3] x;uint8_t mode;int16_t[4] esc;double d;") ==
              8 + 12 + 1 + 8 + 8);
static_assert(fields_bytes("uint64_t timestamp;float x") == 0);     // no final ';'
static_assert(fields_bytes("float x;uint64_t timestamp;") == 0);    // timestamp not first
static_assert(fields_bytes("uint64_t time;") == 0);                 // not named timestamp
static_assert(fields_bytes("uint64_t timestamp;vec3 x;") == 0);     // not a primitive type
static_assert(fields_bytes("uint64_t timestamp;float[] x;") == 0);  // no count
static_assert(fields_bytes("uint64_t timestamp;float[0] x;") == 0);
static_assert(fields_bytes("uint64_t timestamp;float[2a] x;") == 0);
static_assert(fields_bytes("uint64_t timestamp;float ;") == 0);

TEST(UlogWriter, HeaderIsMagicVersionTimestampThenEmptyFlagBits) {
  VectorSink sink;
  Writer<VectorSink> w(sink);
  ASSERT_TRUE(w.begin(0x0102030405060708ULL));
  ASSERT_EQ(sink.messages.size(), 2U);
  EXPECT_EQ(sink.messages[0], (std::vector<std::uint8_t>{0x55, 0x4C, 0x6F, 0x67, 0x01, 0x12, 0x35, 0x01, 0x08, 0x07,
                                                         0x06, 0x05, 0x04, 0x03, 0x02, 0x01}));
  // Flag bits: 8 compat + 8 incompat flag bytes + 3 uint64 appended offsets, all zero.
  EXPECT_EQ(sink.messages[1], message('B', std::vector<std::uint8_t>(40, 0)));
}

TEST(UlogWriter, FormatsComeFirstThenOneSubscriptionPerTopicWithConsecutiveIds) {
  VectorSink sink;
  Writer<VectorSink> w(sink);
  EXPECT_EQ(w.add_topic("estimate", "uint64_t timestamp;float[3] x_m;"), 0);
  EXPECT_EQ(w.add_topic("esc", "uint64_t timestamp;int16_t[4] raw;"), 1);
  ASSERT_TRUE(w.begin_data());
  ASSERT_EQ(sink.messages.size(), 4U);
  EXPECT_EQ(sink.messages[0], message('F', bytes_of("estimate:uint64_t timestamp;float[3] x_m;")));
  EXPECT_EQ(sink.messages[1], message('F', bytes_of("esc:uint64_t timestamp;int16_t[4] raw;")));
  EXPECT_EQ(sink.messages[2], message('A', cat({{0}, le<std::uint16_t>(0), bytes_of("estimate")})));
  EXPECT_EQ(sink.messages[3], message('A', cat({{0}, le<std::uint16_t>(1), bytes_of("esc")})));
  // The definitions section has ended: no format after a subscription, no second begin_data().
  EXPECT_EQ(w.add_topic("late", "uint64_t timestamp;"), -1);
  EXPECT_FALSE(w.begin_data());
  EXPECT_EQ(sink.messages.size(), 4U);
}

TEST(UlogWriter, NoDataBeforeTheSubscriptions) {
  VectorSink sink;
  Writer<VectorSink> w(sink);
  const int id = w.add_topic("t", "uint64_t timestamp;");
  const std::array<std::uint8_t, 8> payload{};
  EXPECT_FALSE(w.data(id, payload));
  ASSERT_TRUE(w.begin_data());
  EXPECT_TRUE(w.data(id, payload));
  EXPECT_EQ(w.counters().malformed, 1U);
}

TEST(UlogWriter, DataCarriesTheIdAndThePackedFieldsOfExactlyTheFormatsSize) {
  VectorSink sink;
  Writer<VectorSink> w(sink);
  const int id = w.add_topic("estimate", "uint64_t timestamp;float[3] x_m;uint8_t mode;");
  ASSERT_EQ(id, 0);
  ASSERT_TRUE(w.begin_data());
  Packer<64> p;
  p.put(std::uint64_t{1234}).put(std::array<float, 3>{1.0F, -2.5F, 3.25F}).put(std::uint8_t{7});
  ASSERT_EQ(p.bytes().size(), 21U);
  ASSERT_TRUE(w.data(id, p.bytes()));
  EXPECT_EQ(sink.messages.back(),
            message('D', cat({le<std::uint16_t>(0), le<std::uint64_t>(1234), le(1.0F), le(-2.5F), le(3.25F), {7}})));
  // One byte short, one byte long, an id never defined: refused, counted, nothing written.
  const std::size_t before = sink.messages.size();
  EXPECT_FALSE(w.data(id, p.bytes().first(20)));
  std::array<std::uint8_t, 22> longer{};
  EXPECT_FALSE(w.data(id, longer));
  EXPECT_FALSE(w.data(1, p.bytes()));
  EXPECT_FALSE(w.data(-1, p.bytes()));
  EXPECT_EQ(sink.messages.size(), before);
  EXPECT_EQ(w.counters().malformed, 4U);
}

TEST(UlogWriter, InformationAndParametersAreTypedKeys) {
  VectorSink sink;
  Writer<VectorSink> w(sink);
  ASSERT_TRUE(w.info("sys_name", "Windhover"));
  ASSERT_TRUE(w.info("time_ref_utc", std::int32_t{-3600}));
  ASSERT_TRUE(w.parameter("MC_ROLL_P", 6.5F));
  ASSERT_TRUE(w.parameter("SYS_AUTOSTART", std::int32_t{4001}));
  const std::string key1 = "char[9] sys_name";
  EXPECT_EQ(sink.messages[0],
            message('I', cat({{static_cast<std::uint8_t>(key1.size())}, bytes_of(key1), bytes_of("Windhover")})));
  const std::string key2 = "int32_t time_ref_utc";
  EXPECT_EQ(sink.messages[1],
            message('I', cat({{static_cast<std::uint8_t>(key2.size())}, bytes_of(key2), le<std::int32_t>(-3600)})));
  const std::string key3 = "float MC_ROLL_P";
  EXPECT_EQ(sink.messages[2], message('P', cat({{static_cast<std::uint8_t>(key3.size())}, bytes_of(key3), le(6.5F)})));
  const std::string key4 = "int32_t SYS_AUTOSTART";
  EXPECT_EQ(sink.messages[3],
            message('P', cat({{static_cast<std::uint8_t>(key4.size())}, bytes_of(key4), le<std::int32_t>(4001)})));
}

TEST(UlogWriter, LoggedTextSyncAndDropoutLayouts) {
  VectorSink sink;
  Writer<VectorSink> w(sink);
  ASSERT_TRUE(w.text(Level::kWarning, 42, "rc lost"));
  ASSERT_TRUE(w.sync());
  EXPECT_EQ(sink.messages[0], message('L', cat({{'4'}, le<std::uint64_t>(42), bytes_of("rc lost")})));
  EXPECT_EQ(sink.messages[1], message('S', {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12}));
  const auto d = dropout_message(250);
  EXPECT_EQ(std::vector<std::uint8_t>(d.begin(), d.end()), message('O', le<std::uint16_t>(250)));
  const auto capped = dropout_message(1'000'000);
  EXPECT_EQ(std::vector<std::uint8_t>(capped.begin(), capped.end()), message('O', le<std::uint16_t>(0xFFFF)));
}

TEST(UlogWriter, TooLongMessagesAndFullTablesAreRefusedWhole) {
  VectorSink sink;
  Writer<VectorSink, 2, 64> w(sink);
  EXPECT_FALSE(w.text(Level::kInfo, 0, std::string(100, 'x')));  // 3 + 1 + 8 + 100 > 64
  EXPECT_TRUE(sink.messages.empty());
  EXPECT_EQ(w.add_topic("a", "uint64_t timestamp;"), 0);
  EXPECT_EQ(w.add_topic("b", "uint64_t timestamp;"), 1);
  EXPECT_EQ(w.add_topic("c", "uint64_t timestamp;"), -1);  // the table holds 2
  EXPECT_EQ(w.add_topic("d", "float x;"), -1);             // no timestamp first
  EXPECT_EQ(w.info(std::string(250, 'k'), "v"), false);    // the key is longer than 255
  EXPECT_EQ(w.counters().malformed, 4U);
}

TEST(UlogWriter, ASinkWithoutRoomIsCountedNotRetried) {
  VectorSink sink;
  sink.accept = false;
  Writer<VectorSink> w(sink);
  EXPECT_FALSE(w.text(Level::kInfo, 1, "a"));
  EXPECT_FALSE(w.sync());
  EXPECT_EQ(w.counters().refused_by_sink, 2U);
  EXPECT_EQ(w.counters().messages, 0U);
}

}  // namespace
}  // namespace windhover::ulog
