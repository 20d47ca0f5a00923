// The recorded stimulus of the cross-target equivalence test: the nominal model, the gains and N
// control steps of (VehicleState, Setpoint) inputs with the outputs the host build of
// control::Cascade gave for them, and the ESC commands the host build of the whole flight loop
// (app::FlightLoop, loop_replay.hpp) gave for the same states. Written by windhover-record-stimulus (host), replayed by
// the host test and by the Cortex-M7 image in qemu (boards/mps2-an500), which compare their outputs with the recorded
// ones (equivalence.hpp).
//
// File layout, all 32-bit little-endian words (both ends are little-endian IEEE-754 machines):
//   header        StimulusHeader (7 words)
//   vehicle       vehicle_field_count floats: for_each_vehicle_field() order, then the frame
//   controller    controller_field_count floats: for_each_controller_field() order (enums as
//                 their value, flags as 0/1)
//   records       record_count x kRecordFloats floats: Inputs then Outputs (below)
// The field lists are the ones the firmware itself validates with, so a change of the config
// structs changes the counts and an old file is rejected instead of misread.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "firmware/control/cascade.hpp"
#include "firmware/control/controller_config.hpp"
#include "firmware/control/types.hpp"
#include "firmware/control/vehicle_params.hpp"
#include "hal/esc_output.hpp"

namespace windhover::boards::equivalence {

inline constexpr std::uint32_t kStimulusMagic = 0x4D495453U;  // "STIM"
inline constexpr std::uint32_t kStimulusVersion = 2U;

struct StimulusHeader {
  std::uint32_t magic{kStimulusMagic};
  std::uint32_t version{kStimulusVersion};
  std::uint32_t record_count{0};
  std::uint32_t vehicle_field_count{0};
  std::uint32_t controller_field_count{0};
  float rate_hz{0.0F};
  std::uint32_t mission{0};  // missions::Mission the flight loop flies (the recorded scenario's)
};
static_assert(sizeof(StimulusHeader) == 28);

// Inputs of one step: VehicleState (attitude, body rate, position, velocity, rotor speeds, flag)
// and Setpoint (x, y, z, yaw, each pos/vel/acc).
inline constexpr std::size_t kInputFloats = 3 * 4 + 4 + 1 + 4 * 3;
// Outputs of one step, in this order.
enum class Output : std::uint8_t {
  kDemandRoll,
  kDemandPitch,
  kDemandYaw,
  kDemandThrust,  // CascadeOutput::demand
  kAchievedRoll,
  kAchievedPitch,
  kAchievedYaw,
  kAchievedThrust,  // mixer.achieved
  kRotorSpeed1,
  kRotorSpeed2,
  kRotorSpeed3,
  kRotorSpeed4,  // mixer.rotor_speed_rad_s
  kThrottle1,
  kThrottle2,
  kThrottle3,
  kThrottle4,  // throttle
  kEscRaw1,
  kEscRaw2,
  kEscRaw3,
  kEscRaw4,  // esc_raw (exact integers)
  kSatRoll,
  kSatPitch,
  kSatYaw,
  kSatThrust,  // mixer.saturation (0/1)
  kLoopEscRaw1,
  kLoopEscRaw2,
  kLoopEscRaw3,
  kLoopEscRaw4,  // FlightLoop's EscCommand.raw
  kLoopArmed,    // FlightLoop's EscCommand.armed
  kCount
};
inline constexpr std::size_t kOutputFloats = static_cast<std::size_t>(Output::kCount);
inline constexpr std::size_t kRecordFloats = kInputFloats + kOutputFloats;
inline constexpr std::size_t kRecordBytes = kRecordFloats * sizeof(float);

inline constexpr std::array<const char*, kOutputFloats> kOutputNames{
    "demand.roll_Nm",    "demand.pitch_Nm", "demand.yaw_Nm",     "demand.thrust_N",  "achieved.roll_Nm",
    "achieved.pitch_Nm", "achieved.yaw_Nm", "achieved.thrust_N", "rotor_speed_1",    "rotor_speed_2",
    "rotor_speed_3",     "rotor_speed_4",   "throttle_1",        "throttle_2",       "throttle_3",
    "throttle_4",        "esc_raw_1",       "esc_raw_2",         "esc_raw_3",        "esc_raw_4",
    "saturated.roll",    "saturated.pitch", "saturated.yaw",     "saturated.thrust", "loop.esc_raw_1",
    "loop.esc_raw_2",    "loop.esc_raw_3",  "loop.esc_raw_4",    "loop.armed"};

using OutputValues = std::array<float, kOutputFloats>;

struct StepInputs {
  control::VehicleState state{};
  control::Setpoint setpoint{};
};

// Sequential float access over a buffer (bounds-checked; `ok()` turns false on overrun).
class FloatCursor {
 public:
  explicit FloatCursor(std::span<float> data) : data_(data) {}
  void put(float value) {
    if (next_ < data_.size()) {
      data_[next_] = value;
    } else {
      overrun_ = true;
    }
    ++next_;
  }
  float take() {
    if (next_ < data_.size()) {
      return data_[next_++];
    }
    overrun_ = true;
    ++next_;
    return 0.0F;
  }
  [[nodiscard]] bool ok() const { return !overrun_; }
  [[nodiscard]] std::size_t used() const { return next_; }

 private:
  std::span<float> data_;
  std::size_t next_{0};
  bool overrun_{false};
};

namespace detail {

// One visitor for both directions of for_each_controller_field()/for_each_vehicle_field().
template <bool kWrite>
struct FieldCodec {
  FloatCursor* cursor;
  template <typename Range>
  void operator()(const char* /*key*/, float& value, Range /*min*/, Range /*max*/) const {
    if constexpr (kWrite) {
      cursor->put(value);
    } else {
      value = cursor->take();
    }
  }
  template <typename Enum, std::size_t N>
  void operator()(const char* /*key*/, Enum& value, const std::array<const char*, N>& /*names*/) const {
    if constexpr (kWrite) {
      cursor->put(static_cast<float>(static_cast<unsigned>(value)));
    } else {
      value = static_cast<Enum>(static_cast<unsigned>(cursor->take()));
    }
  }
  void operator()(const char* /*key*/, bool& value) const {
    if constexpr (kWrite) {
      cursor->put(value ? 1.0F : 0.0F);
    } else {
      value = cursor->take() != 0.0F;
    }
  }
};

template <bool kWrite>
void code_vehicle(control::VehicleParams<float>& p, FloatCursor& cursor) {
  control::for_each_vehicle_field(p, FieldCodec<kWrite>{&cursor});
  if constexpr (kWrite) {
    cursor.put(static_cast<float>(static_cast<unsigned>(p.frame)));
  } else {
    p.frame = static_cast<control::FrameType>(static_cast<unsigned>(cursor.take()));
  }
}

}  // namespace detail

[[nodiscard]] inline std::size_t vehicle_field_count() {
  std::array<float, 64> scratch{};
  FloatCursor cursor(scratch);
  control::VehicleParams<float> p{};
  detail::code_vehicle<true>(p, cursor);
  return cursor.used();
}

[[nodiscard]] inline std::size_t controller_field_count() {
  std::array<float, 256> scratch{};
  FloatCursor cursor(scratch);
  control::ControllerConfig c{};
  control::for_each_controller_field(c, detail::FieldCodec<true>{&cursor});
  return cursor.used();
}

inline void encode_vehicle(const control::VehicleParams<float>& params, FloatCursor& cursor) {
  control::VehicleParams<float> copy = params;
  detail::code_vehicle<true>(copy, cursor);
}
inline void decode_vehicle(FloatCursor& cursor, control::VehicleParams<float>& params) {
  detail::code_vehicle<false>(params, cursor);
}
inline void encode_controller(const control::ControllerConfig& config, FloatCursor& cursor) {
  control::ControllerConfig copy = config;
  control::for_each_controller_field(copy, detail::FieldCodec<true>{&cursor});
}
inline void decode_controller(FloatCursor& cursor, control::ControllerConfig& config) {
  control::for_each_controller_field(config, detail::FieldCodec<false>{&cursor});
}

namespace detail {
inline void put3(FloatCursor& c, const control::Vec3f& v) {
  c.put(v(0));
  c.put(v(1));
  c.put(v(2));
}
inline control::Vec3f take3(FloatCursor& c) {
  const float x = c.take();
  const float y = c.take();
  const float z = c.take();
  return {x, y, z};
}
inline void put_axis(FloatCursor& c, const control::AxisReference& a) {
  c.put(a.pos);
  c.put(a.vel);
  c.put(a.acc);
}
inline control::AxisReference take_axis(FloatCursor& c) {
  control::AxisReference a;
  a.pos = c.take();
  a.vel = c.take();
  a.acc = c.take();
  return a;
}
}  // namespace detail

inline void encode_inputs(const StepInputs& in, FloatCursor& c) {
  detail::put3(c, in.state.attitude_rad);
  detail::put3(c, in.state.body_rate_rad_s);
  detail::put3(c, in.state.position_m);
  detail::put3(c, in.state.velocity_m_s);
  for (float w : in.state.rotor_speed_rad_s) {
    c.put(w);
  }
  c.put(in.state.rotor_speed_valid ? 1.0F : 0.0F);
  detail::put_axis(c, in.setpoint.x);
  detail::put_axis(c, in.setpoint.y);
  detail::put_axis(c, in.setpoint.z);
  detail::put_axis(c, in.setpoint.yaw);
}

inline void decode_inputs(FloatCursor& c, StepInputs& in) {
  in.state.attitude_rad = detail::take3(c);
  in.state.body_rate_rad_s = detail::take3(c);
  in.state.position_m = detail::take3(c);
  in.state.velocity_m_s = detail::take3(c);
  for (float& w : in.state.rotor_speed_rad_s) {
    w = c.take();
  }
  in.state.rotor_speed_valid = c.take() != 0.0F;
  in.setpoint.x = detail::take_axis(c);
  in.setpoint.y = detail::take_axis(c);
  in.setpoint.z = detail::take_axis(c);
  in.setpoint.yaw = detail::take_axis(c);
}

// The cascade's part of the outputs (the flight loop's part is filled by set_loop_outputs).
[[nodiscard]] inline OutputValues output_values(const control::CascadeOutput& out) {
  const control::MixerOutput& m = out.mixer;
  const auto flag = [](bool b) { return b ? 1.0F : 0.0F; };
  return OutputValues{out.demand.roll_Nm,
                      out.demand.pitch_Nm,
                      out.demand.yaw_Nm,
                      out.demand.thrust_N,
                      m.achieved.roll_Nm,
                      m.achieved.pitch_Nm,
                      m.achieved.yaw_Nm,
                      m.achieved.thrust_N,
                      m.rotor_speed_rad_s[0],
                      m.rotor_speed_rad_s[1],
                      m.rotor_speed_rad_s[2],
                      m.rotor_speed_rad_s[3],
                      out.throttle[0],
                      out.throttle[1],
                      out.throttle[2],
                      out.throttle[3],
                      static_cast<float>(out.esc_raw[0]),
                      static_cast<float>(out.esc_raw[1]),
                      static_cast<float>(out.esc_raw[2]),
                      static_cast<float>(out.esc_raw[3]),
                      flag(m.saturation.roll),
                      flag(m.saturation.pitch),
                      flag(m.saturation.yaw),
                      flag(m.saturation.thrust),
                      0.0F,
                      0.0F,
                      0.0F,
                      0.0F,
                      0.0F};
}

inline void set_loop_outputs(const hal::EscCommand& command, OutputValues& values) {
  for (std::size_t i = 0; i < hal::kEscCount; ++i) {
    values[static_cast<std::size_t>(Output::kLoopEscRaw1) + i] = static_cast<float>(command.raw[i]);
  }
  values[static_cast<std::size_t>(Output::kLoopArmed)] = command.armed ? 1.0F : 0.0F;
}

inline void encode_outputs(const OutputValues& values, FloatCursor& c) {
  for (float v : values) {
    c.put(v);
  }
}
inline void decode_outputs(FloatCursor& c, OutputValues& values) {
  for (float& v : values) {
    v = c.take();
  }
}

// Raw words <-> floats (the file is a sequence of little-endian 32-bit words).
inline void floats_from_bytes(std::span<const std::uint8_t> bytes, std::span<float> out) {
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
}

}  // namespace windhover::boards::equivalence
