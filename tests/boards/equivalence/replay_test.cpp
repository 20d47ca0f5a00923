// Host side of the cross-target equivalence test: the recorded stimulus replays bit-exactly
// through the host's own control::Cascade (so any difference the Cortex-M7 run shows comes from
// the target, not from the recording or the replay code), and the tolerance check rejects what
// it must reject.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "tests/boards/equivalence/equivalence.hpp"
#include "tests/boards/equivalence/loop_replay.hpp"
#include "tests/boards/equivalence/replay.hpp"
#include "tests/boards/equivalence/stimulus_format.hpp"

namespace windhover::boards::equivalence {
namespace {

// Bytes from memory, the way the M7 reads semihosting chunks.
class MemorySource {
 public:
  explicit MemorySource(std::vector<std::uint8_t> bytes) : bytes_(std::move(bytes)) {}
  std::size_t read(std::span<std::uint8_t> out) {
    const std::size_t n = std::min(out.size(), bytes_.size() - at_);
    std::copy_n(bytes_.begin() + static_cast<std::ptrdiff_t>(at_), n, out.begin());
    at_ += n;
    return n;
  }

 private:
  std::vector<std::uint8_t> bytes_;
  std::size_t at_{0};
};

std::vector<std::uint8_t> load_stimulus() {
  std::vector<std::uint8_t> bytes;
  std::FILE* f = std::fopen(WINDHOVER_STIMULUS_FILE, "rb");
  if (f == nullptr) {
    return bytes;
  }
  std::array<std::uint8_t, 65536> chunk{};
  std::size_t n = 0;
  while ((n = std::fread(chunk.data(), 1, chunk.size(), f)) > 0) {
    bytes.insert(bytes.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(n));
  }
  std::fclose(f);
  return bytes;
}

const std::vector<std::uint8_t>& stimulus() {
  static const std::vector<std::uint8_t> bytes = load_stimulus();
  return bytes;
}

TEST(CrossTargetStimulus, ReplaysBitExactlyThroughTheHostCascade) {
  ASSERT_FALSE(stimulus().empty()) << "missing " << WINDHOVER_STIMULUS_FILE;
  MemorySource source(stimulus());
  StimulusReader<MemorySource> reader(source);
  control::Cascade cascade;
  ASSERT_EQ(reader.open(cascade), ReplayError::kNone);
  static LoopReplay loop;
  ASSERT_TRUE(loop.configure(reader.nominal(), reader.config(), reader.header().rate_hz,
                             static_cast<missions::Mission>(reader.header().mission))
                  .ok());
  Comparison comparison;
  StepInputs in;
  OutputValues host{};
  std::uint32_t step = 0;
  std::uint32_t armed = 0;
  while (reader.next(in, host)) {
    OutputValues replayed = output_values(cascade.step(in.state, in.setpoint));
    set_loop_outputs(loop.step(in.state), replayed);
    armed += replayed[static_cast<std::size_t>(Output::kLoopArmed)] != 0.0F ? 1U : 0U;
    comparison.add(step++, replayed, host);
  }
  EXPECT_EQ(armed, step) << "the flight loop must arm on the first step and fly every recorded state";
  EXPECT_EQ(reader.error(), ReplayError::kNone);
  EXPECT_EQ(step, reader.header().record_count);
  EXPECT_TRUE(comparison.passed());
  for (std::size_t i = 0; i < kOutputFloats; ++i) {
    EXPECT_EQ(comparison.stats(static_cast<Output>(i)).differing_steps, 0U) << kOutputNames[i];
  }
}

// The recording exercises what the comparison is for: thousands of steps, measured rotor
// speeds in use, motors commanded away from hover, a saturated mixer in some steps.
TEST(CrossTargetStimulus, CoversTelemetryAndVaryingCommands) {
  MemorySource source(stimulus());
  StimulusReader<MemorySource> reader(source);
  control::Cascade cascade;
  ASSERT_EQ(reader.open(cascade), ReplayError::kNone);
  EXPECT_GE(reader.header().record_count, 5000U);
  StepInputs in;
  OutputValues host{};
  std::size_t telemetry = 0;
  std::size_t saturated = 0;
  float raw_min = 8191.0F;
  float raw_max = 0.0F;
  while (reader.next(in, host)) {
    telemetry += in.state.rotor_speed_valid ? 1U : 0U;
    for (std::size_t i = static_cast<std::size_t>(Output::kSatRoll); i <= static_cast<std::size_t>(Output::kSatThrust);
         ++i) {
      if (host[i] != 0.0F) {
        ++saturated;
        break;
      }
    }
    for (std::size_t i = static_cast<std::size_t>(Output::kEscRaw1); i <= static_cast<std::size_t>(Output::kEscRaw4);
         ++i) {
      raw_min = std::min(raw_min, host[i]);
      raw_max = std::max(raw_max, host[i]);
    }
  }
  EXPECT_GT(telemetry, 0U);
  EXPECT_GT(raw_max - raw_min, 500.0F);
  EXPECT_GT(saturated, 0U);
}

TEST(CrossTargetTolerance, AcceptsRoundingSizedDifferencesAndRejectsLargerOnes) {
  OutputValues host{};
  host[static_cast<std::size_t>(Output::kDemandThrust)] = 15.0F;
  host[static_cast<std::size_t>(Output::kRotorSpeed1)] = 800.0F;
  host[static_cast<std::size_t>(Output::kThrottle1)] = 0.6F;
  host[static_cast<std::size_t>(Output::kEscRaw1)] = 4915.0F;
  host[static_cast<std::size_t>(Output::kSatRoll)] = 1.0F;

  const auto check = [&](Output o, float target_value) {
    OutputValues target = host;
    target[static_cast<std::size_t>(o)] = target_value;
    Comparison c;
    c.add(0, target, host);
    return c.passed();
  };
  EXPECT_TRUE(check(Output::kDemandThrust, 15.0F * (1.0F + 2e-6F)));
  EXPECT_FALSE(check(Output::kDemandThrust, 15.0F * (1.0F + 3e-4F)));
  EXPECT_TRUE(check(Output::kRotorSpeed1, 800.01F));
  EXPECT_FALSE(check(Output::kRotorSpeed1, 800.5F));
  EXPECT_TRUE(check(Output::kThrottle1, 0.60001F));
  EXPECT_FALSE(check(Output::kThrottle1, 0.601F));
  EXPECT_TRUE(check(Output::kEscRaw1, 4916.0F));
  EXPECT_FALSE(check(Output::kEscRaw1, 4917.0F));
  EXPECT_FALSE(check(Output::kSatRoll, 0.0F));
  EXPECT_FALSE(check(Output::kDemandRoll, std::numeric_limits<float>::quiet_NaN()));
}

TEST(CrossTargetStimulus, ReaderRejectsForeignAndTruncatedFiles) {
  control::Cascade cascade;
  {
    std::vector<std::uint8_t> bytes = stimulus();
    ASSERT_GT(bytes.size(), 4U);
    bytes.at(0) ^= 0xFFU;
    MemorySource source(bytes);
    StimulusReader<MemorySource> reader(source);
    EXPECT_EQ(reader.open(cascade), ReplayError::kBadMagic);
  }
  {
    std::vector<std::uint8_t> bytes = stimulus();
    bytes.at(12) ^= 0x01U;  // vehicle_field_count
    MemorySource source(bytes);
    StimulusReader<MemorySource> reader(source);
    EXPECT_EQ(reader.open(cascade), ReplayError::kFieldListMismatch);
  }
  {
    std::vector<std::uint8_t> bytes(stimulus().begin(), stimulus().begin() + 16);
    MemorySource source(bytes);
    StimulusReader<MemorySource> reader(source);
    EXPECT_EQ(reader.open(cascade), ReplayError::kTruncated);
  }
  {
    std::vector<std::uint8_t> bytes = stimulus();
    bytes.resize(bytes.size() - kRecordBytes / 2);  // the last record cut in half
    MemorySource source(bytes);
    StimulusReader<MemorySource> reader(source);
    ASSERT_EQ(reader.open(cascade), ReplayError::kNone);
    StepInputs in;
    OutputValues host{};
    std::uint32_t n = 0;
    while (reader.next(in, host)) {
      ++n;
    }
    EXPECT_EQ(n + 1U, reader.header().record_count);
    EXPECT_EQ(reader.error(), ReplayError::kTruncated);
  }
}

}  // namespace
}  // namespace windhover::boards::equivalence
