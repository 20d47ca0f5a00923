// Reading a stimulus file back, for the host replay test and the Cortex-M7 image alike. The byte
// source is whatever the platform has (a FILE* on the host, semihosting reads in qemu): any type
// with `std::size_t read(std::span<std::uint8_t>)` returning the bytes read. No heap.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "firmware/control/cascade.hpp"
#include "tests/boards/equivalence/stimulus_format.hpp"

namespace windhover::boards::equivalence {

enum class ReplayError : std::uint8_t {
  kNone = 0,
  kTruncated,          // the file ended inside the header, the config or a record
  kBadMagic,           // not a stimulus file
  kVersionMismatch,    // written by another version of the format
  kFieldListMismatch,  // written by a build whose config structs have other fields
  kConfigRejected,     // control::Cascade::configure() refused the recorded config
};

[[nodiscard]] inline const char* to_string(ReplayError e) {
  switch (e) {
    case ReplayError::kNone:
      return "none";
    case ReplayError::kTruncated:
      return "stimulus file truncated";
    case ReplayError::kBadMagic:
      return "not a stimulus file (bad magic)";
    case ReplayError::kVersionMismatch:
      return "stimulus format version mismatch";
    case ReplayError::kFieldListMismatch:
      return "config field lists differ from this build's (re-record)";
    case ReplayError::kConfigRejected:
      return "recorded configuration rejected by Cascade::configure";
  }
  return "?";
}

template <typename Source>
class StimulusReader {
 public:
  explicit StimulusReader(Source& source) : source_(source) {}

  // Reads the header and the configuration and configures `cascade` with them.
  [[nodiscard]] ReplayError open(control::Cascade& cascade) {
    std::array<std::uint8_t, sizeof(StimulusHeader)> raw{};
    if (source_.read(raw) != raw.size()) {
      return ReplayError::kTruncated;
    }
    std::memcpy(&header_, raw.data(), raw.size());
    if (header_.magic != kStimulusMagic) {
      return ReplayError::kBadMagic;
    }
    if (header_.version != kStimulusVersion) {
      return ReplayError::kVersionMismatch;
    }
    if (header_.vehicle_field_count != vehicle_field_count() ||
        header_.controller_field_count != controller_field_count()) {
      return ReplayError::kFieldListMismatch;
    }
    std::array<float, kMaxConfigFloats> values{};
    const std::size_t count = header_.vehicle_field_count + header_.controller_field_count;
    if (count > values.size() || !read_floats(std::span<float>(values.data(), count))) {
      return count > values.size() ? ReplayError::kFieldListMismatch : ReplayError::kTruncated;
    }
    FloatCursor cursor(std::span<float>(values.data(), count));
    decode_vehicle(cursor, nominal_);
    decode_controller(cursor, config_);
    if (!cascade.configure(nominal_, config_, header_.rate_hz).ok()) {
      return ReplayError::kConfigRejected;
    }
    return ReplayError::kNone;
  }

  // The next record; false at the end (check `error()` for truncation).
  [[nodiscard]] bool next(StepInputs& inputs, OutputValues& host_outputs) {
    if (read_ == header_.record_count) {
      return false;
    }
    std::array<float, kRecordFloats> record{};
    if (!read_floats(record)) {
      error_ = ReplayError::kTruncated;
      return false;
    }
    FloatCursor cursor(record);
    decode_inputs(cursor, inputs);
    decode_outputs(cursor, host_outputs);
    ++read_;
    return true;
  }

  [[nodiscard]] const StimulusHeader& header() const { return header_; }
  [[nodiscard]] const control::VehicleParams<float>& nominal() const { return nominal_; }
  [[nodiscard]] const control::ControllerConfig& config() const { return config_; }
  [[nodiscard]] ReplayError error() const { return error_; }

 private:
  static constexpr std::size_t kMaxConfigFloats = 256;

  bool read_floats(std::span<float> out) {
    std::array<std::uint8_t, kRecordBytes> bytes{};
    std::size_t done = 0;
    while (done < out.size()) {
      const std::size_t n = std::min(out.size() - done, bytes.size() / sizeof(float));
      const std::span<std::uint8_t> chunk(bytes.data(), n * sizeof(float));
      if (source_.read(chunk) != chunk.size()) {
        return false;
      }
      floats_from_bytes(chunk, out.subspan(done, n));
      done += n;
    }
    return true;
  }

  Source& source_;
  StimulusHeader header_{};
  control::VehicleParams<float> nominal_{};
  control::ControllerConfig config_{};
  std::uint32_t read_{0};
  ReplayError error_{ReplayError::kNone};
};

}  // namespace windhover::boards::equivalence
