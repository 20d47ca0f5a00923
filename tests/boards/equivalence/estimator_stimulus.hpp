// The recorded stimulus of the estimator's cross-target test: the filter's configuration and N
// steps of 1 ms, each with the IMU sample, the barometer, magnetometer and GNSS samples that
// arrived in it, the simulation's truth, and what the host build of estimation::Eskf estimated
// after it. Written by windhover-record-estimator-stimulus (host, from the synthetic flights of
// tests/estimation/synthetic.hpp); replayed by the host test (estimator_replay_test.cpp, which
// must be bit-exact) and by the Cortex-M7 image in qemu (tests/boards/qemu/estimator_main.cpp),
// which compares its estimate with the host's (tolerance: EstimatorComparison below).
//
// File layout, all 32-bit little-endian words (IEEE-754 binary32 for floats):
//   header   EstimatorStimulusHeader (6 words)
//   config   config_field_count floats, for_each_eskf_field() order
//   records  record_count x kEstimatorRecordWords words (EstimatorRecord, encode() order)
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "firmware/estimation/eskf.hpp"
#include "firmware/estimation/eskf_config.hpp"
#include "hal/sensor_input.hpp"

namespace windhover::boards::equivalence {

inline constexpr std::uint32_t kEstimatorStimulusMagic = 0x464B5345U;  // "ESKF"
inline constexpr std::uint32_t kEstimatorStimulusVersion = 1U;

struct EstimatorStimulusHeader {
  std::uint32_t magic{kEstimatorStimulusMagic};
  std::uint32_t version{kEstimatorStimulusVersion};
  std::uint32_t record_count{0};
  std::uint32_t config_field_count{0};
  std::uint32_t imu_rate_hz{0};
  std::uint32_t seed{0};
};
static_assert(sizeof(EstimatorStimulusHeader) == 24);

// What the host's filter had after a step (compared on the target).
struct EstimateValues {
  estimation::NominalState x{};
  std::array<float, estimation::kErrorStateCount> p_diag{};
  std::uint32_t mode{0};
  std::uint32_t accepted_total{0};  // sum over sensors of Health::accepted
  std::uint32_t rejected_total{0};  // sum over sensors of Health::rejected
};

// The simulation's truth at the end of the step (for the target's accuracy check).
struct TruthValues {
  std::array<float, 3> position_m{};
  std::array<float, 4> attitude_wxyz{};
};

struct EstimatorRecord {
  hal::ImuSample imu{};
  bool has_baro{false};
  bool has_mag{false};
  bool has_gnss{false};
  hal::BaroSample baro{};
  hal::MagSample mag{};
  hal::GnssSample gnss{};
  TruthValues truth{};
  EstimateValues host{};
};

inline constexpr std::size_t kEstimatorRecordWords = 1 + 11 + 6 + 7 + 16 + 7 + (17 + 16 + 3);
inline constexpr std::size_t kEstimatorRecordBytes = kEstimatorRecordWords * 4;

// Sequential access to the words of one record (bounds-checked; ok() turns false on overrun).
class WordCursor {
 public:
  explicit WordCursor(std::span<std::uint32_t> words) : words_(words) {}
  void put(std::uint32_t w) {
    if (next_ < words_.size()) {
      words_[next_] = w;
    } else {
      overrun_ = true;
    }
    ++next_;
  }
  void put_f(float f) { put(std::bit_cast<std::uint32_t>(f)); }
  void put_u64(std::uint64_t v) {
    put(static_cast<std::uint32_t>(v & 0xFFFFFFFFU));
    put(static_cast<std::uint32_t>(v >> 32U));
  }
  std::uint32_t take() {
    if (next_ < words_.size()) {
      return words_[next_++];
    }
    overrun_ = true;
    ++next_;
    return 0U;
  }
  float take_f() { return std::bit_cast<float>(take()); }
  std::uint64_t take_u64() {
    const std::uint64_t lo = take();
    const std::uint64_t hi = take();
    return lo | (hi << 32U);
  }
  [[nodiscard]] bool ok() const { return !overrun_; }
  [[nodiscard]] std::size_t used() const { return next_; }

 private:
  std::span<std::uint32_t> words_;
  std::size_t next_{0};
  bool overrun_{false};
};

// One function for both directions, so that the two can never disagree on the order.
template <bool kWrite>
struct RecordCodec {
  WordCursor* c;
  void u32(std::uint32_t& v) const {
    if constexpr (kWrite) {
      c->put(v);
    } else {
      v = c->take();
    }
  }
  void u64(std::uint64_t& v) const {
    if constexpr (kWrite) {
      c->put_u64(v);
    } else {
      v = c->take_u64();
    }
  }
  void f32(float& v) const {
    if constexpr (kWrite) {
      c->put_f(v);
    } else {
      v = c->take_f();
    }
  }
  void flag(bool& v) const {
    std::uint32_t w = v ? 1U : 0U;
    u32(w);
    v = w != 0U;
  }
  template <std::size_t N>
  void f32(std::array<float, N>& a) const {
    for (float& v : a) {
      f32(v);
    }
  }
  template <typename Vec>
  void vec(Vec& v) const {
    for (int i = 0; i < v.size(); ++i) {
      f32(v(i));
    }
  }
};

template <bool kWrite>
void code_record(EstimatorRecord& r, WordCursor& cursor) {
  const RecordCodec<kWrite> k{&cursor};
  std::uint32_t present = (r.has_baro ? 1U : 0U) | (r.has_mag ? 2U : 0U) | (r.has_gnss ? 4U : 0U);
  k.u32(present);
  r.has_baro = (present & 1U) != 0U;
  r.has_mag = (present & 2U) != 0U;
  r.has_gnss = (present & 4U) != 0U;
  // IMU: 11 words.
  k.u64(r.imu.timestamp_us);
  k.u32(r.imu.sequence);
  k.flag(r.imu.valid);
  k.f32(r.imu.gyro_rad_s);
  k.f32(r.imu.accel_m_s2);
  k.f32(r.imu.dt_s);
  // Barometer: 6.
  k.u64(r.baro.timestamp_us);
  k.u32(r.baro.sequence);
  k.flag(r.baro.valid);
  k.f32(r.baro.pressure_Pa);
  k.f32(r.baro.temperature_K);
  // Magnetometer: 7.
  k.u64(r.mag.timestamp_us);
  k.u32(r.mag.sequence);
  k.flag(r.mag.valid);
  k.f32(r.mag.field_gauss);
  // GNSS: 16.
  k.u64(r.gnss.timestamp_us);
  k.u64(r.gnss.fix_time_us);
  k.u32(r.gnss.sequence);
  k.flag(r.gnss.valid);
  std::uint32_t fix =
      static_cast<std::uint32_t>(r.gnss.fix_type) | (static_cast<std::uint32_t>(r.gnss.satellites) << 8U);
  k.u32(fix);
  r.gnss.fix_type = static_cast<hal::GnssFixType>(fix & 0xFFU);
  r.gnss.satellites = static_cast<std::uint8_t>((fix >> 8U) & 0xFFU);
  k.f32(r.gnss.position_m);
  k.f32(r.gnss.velocity_m_s);
  k.f32(r.gnss.horizontal_accuracy_m);
  k.f32(r.gnss.vertical_accuracy_m);
  k.f32(r.gnss.speed_accuracy_m_s);
  // Truth: 7.
  k.f32(r.truth.position_m);
  k.f32(r.truth.attitude_wxyz);
  // Host estimate: 17 + 16 + 3.
  k.vec(r.host.x.position_m);
  k.vec(r.host.x.velocity_m_s);
  k.f32(r.host.x.attitude.w());
  k.f32(r.host.x.attitude.x());
  k.f32(r.host.x.attitude.y());
  k.f32(r.host.x.attitude.z());
  k.vec(r.host.x.gyro_bias_rad_s);
  k.vec(r.host.x.accel_bias_m_s2);
  k.f32(r.host.x.baro_offset_m);
  k.f32(r.host.p_diag);
  k.u32(r.host.mode);
  k.u32(r.host.accepted_total);
  k.u32(r.host.rejected_total);
}

// The values compared: the filter's state after a step, as a record stores them.
[[nodiscard]] inline EstimateValues estimate_values(const estimation::Eskf& eskf) {
  EstimateValues v;
  v.x = eskf.state();
  for (int i = 0; i < estimation::kErrorStateCount; ++i) {
    v.p_diag[static_cast<std::size_t>(i)] = eskf.covariance()(i, i);
  }
  const estimation::Health h = eskf.health(eskf.time_us());
  v.mode = static_cast<std::uint32_t>(h.mode);
  for (std::size_t s = 0; s < estimation::kSensorCount; ++s) {
    v.accepted_total += h.accepted[s];
    v.rejected_total += h.rejected[s];
  }
  return v;
}

// The configuration as floats, in for_each_eskf_field() order.
template <typename F>
void for_each_config_value(estimation::EskfConfig& c, F&& f) {
  estimation::for_each_eskf_field(c,
                                  [&](const char* /*key*/, float& value, double /*min*/, double /*max*/) { f(value); });
}
[[nodiscard]] inline std::uint32_t eskf_config_field_count() {
  estimation::EskfConfig c{};
  std::uint32_t n = 0;
  for_each_config_value(c, [&](float& /*value*/) { ++n; });
  return n;
}

enum class EstimatorReplayError : std::uint8_t {
  kNone = 0,
  kTruncated,
  kBadMagic,
  kVersionMismatch,
  kFieldListMismatch,  // written by a build whose EskfConfig has other fields: re-record
  kConfigRejected,     // Eskf::configure() refused the recorded configuration
};

[[nodiscard]] inline const char* to_string(EstimatorReplayError e) {
  switch (e) {
    case EstimatorReplayError::kNone:
      return "none";
    case EstimatorReplayError::kTruncated:
      return "estimator stimulus file truncated";
    case EstimatorReplayError::kBadMagic:
      return "not an estimator stimulus file (bad magic)";
    case EstimatorReplayError::kVersionMismatch:
      return "estimator stimulus format version mismatch";
    case EstimatorReplayError::kFieldListMismatch:
      return "EskfConfig fields differ from this build's (re-record)";
    case EstimatorReplayError::kConfigRejected:
      return "recorded configuration rejected by Eskf::configure";
  }
  return "?";
}

// Reads a file back: Source has `std::size_t read(std::span<std::uint8_t>)` (a FILE* on the host,
// semihosting on the M7). No heap.
template <typename Source>
class EstimatorStimulusReader {
 public:
  explicit EstimatorStimulusReader(Source& source) : source_(source) {}

  // Reads the header and the configuration and configures `eskf` with it.
  [[nodiscard]] EstimatorReplayError open(estimation::Eskf& eskf) {
    std::array<std::uint8_t, sizeof(EstimatorStimulusHeader)> raw{};
    if (source_.read(raw) != raw.size()) {
      return EstimatorReplayError::kTruncated;
    }
    std::memcpy(&header_, raw.data(), raw.size());
    if (header_.magic != kEstimatorStimulusMagic) {
      return EstimatorReplayError::kBadMagic;
    }
    if (header_.version != kEstimatorStimulusVersion) {
      return EstimatorReplayError::kVersionMismatch;
    }
    if (header_.config_field_count != eskf_config_field_count() || header_.config_field_count > kMaxConfigWords) {
      return EstimatorReplayError::kFieldListMismatch;
    }
    std::array<std::uint32_t, kMaxConfigWords> words{};
    if (!read_words(std::span<std::uint32_t>(words.data(), header_.config_field_count))) {
      return EstimatorReplayError::kTruncated;
    }
    std::size_t i = 0;
    for_each_config_value(config_, [&](float& value) { value = std::bit_cast<float>(words[i++]); });
    if (!eskf.configure(config_).ok()) {
      return EstimatorReplayError::kConfigRejected;
    }
    return EstimatorReplayError::kNone;
  }

  // The next record; false at the end (check error() for truncation).
  [[nodiscard]] bool next(EstimatorRecord& record) {
    if (read_ == header_.record_count) {
      return false;
    }
    std::array<std::uint32_t, kEstimatorRecordWords> words{};
    if (!read_words(words)) {
      error_ = EstimatorReplayError::kTruncated;
      return false;
    }
    WordCursor cursor(words);
    code_record<false>(record, cursor);
    ++read_;
    return true;
  }

  [[nodiscard]] const EstimatorStimulusHeader& header() const { return header_; }
  [[nodiscard]] const estimation::EskfConfig& config() const { return config_; }
  [[nodiscard]] EstimatorReplayError error() const { return error_; }

 private:
  static constexpr std::size_t kMaxConfigWords = 128;

  bool read_words(std::span<std::uint32_t> out) {
    const std::span<std::uint8_t> bytes(reinterpret_cast<std::uint8_t*>(out.data()), out.size_bytes());
    return source_.read(bytes) == bytes.size();
  }

  Source& source_;
  EstimatorStimulusHeader header_{};
  estimation::EskfConfig config_{};
  std::uint32_t read_{0};
  EstimatorReplayError error_{EstimatorReplayError::kNone};
};

// ---- Comparison of the target's estimate with the host's -----------------------------------
//
// Per step, the difference of the two estimates is taken as an error state (dp, dv, dtheta with
// q_target = q_host * Exp(dtheta), db_g, db_a, db_h: the filter's own definition) and each entry
// is divided by the host's 1-sigma for it, sqrt(P_ii): a step passes when every normalized entry
// is within kNormalizedTolerance, diag(P) agrees within kCovarianceRelTolerance, and the discrete
// outcomes (mode, the numbers of measurements accepted and rejected by the gates) are equal.
// Why (README of boards/mps2-an500, "Estimator tolerance"): both builds run the same
// single-precision source, without FMA on either side (-ffp-contract=off on the M7, SSE2 on the
// host), but they do not round identically:
//   - Eigen vectorizes the 16x16 products of the covariance on x86-64 (SSE, 4 lanes), which sums
//     in another order than the M7's scalar code: ~1 ulp per dot product, in every prediction
//     and every update. This is most of the difference: a host build with EIGEN_DONT_VECTORIZE
//     reproduces the M7's figures to 2-3 digits;
//   - libm: newlib's sinf/cosf/atan2f/powf against glibc's, a few ulp per call (the quaternion
//     exponential of every prediction, the magnetometer heading, the ISA altitude of every baro
//     sample): 10 to 100 times less than the above (M7 against a scalar host build).
// The filter corrects a difference in its state like any other error, so it does not grow with
// time; the slowest-corrected directions (yaw and the z gyro bias, observed through the heading
// alone) carry the most: measured 0.3-2.8 % of sigma over four flights (three seeds of 20 s, one
// of 60 s), diag(P) within 0.5 %. A tenth of sigma (and 2 % of P) changes no decision of the
// flight loop or of the gates (a gate decision that did flip is caught by the discrete check),
// while a miscompilation, an ABI slip (double promotion, flush-to-zero) or a dropped term moves
// the estimate by the order of sigma or more.
enum class EstimateQuantity : std::uint8_t {
  kPosition,    // m; normalized: max over the axes of |d| / sigma
  kVelocity,    // m/s
  kAttitude,    // rad (angle of q_host^-1 q_target); normalized per local axis
  kGyroBias,    // rad/s
  kAccelBias,   // m/s^2
  kBaroOffset,  // m
  kCovariance,  // relative difference of diag(P), max over the 16 entries
  kDiscrete,    // mode, accepted and rejected counts (must be equal)
  kCount
};
inline constexpr std::size_t kEstimateQuantities = static_cast<std::size_t>(EstimateQuantity::kCount);
inline constexpr std::array<const char*, kEstimateQuantities> kEstimateQuantityNames{
    "position_m",      "velocity_m_s",  "attitude_rad", "gyro_bias_rad_s",
    "accel_bias_m_s2", "baro_offset_m", "P_diag_rel",   "mode+gate_counts"};
inline constexpr float kNormalizedTolerance = 0.1F;        // |d_i| / sigma_i
inline constexpr float kCovarianceRelTolerance = 2.0e-2F;  // |dP_ii| / P_ii

struct QuantityStats {
  float max_diff{0.0F};        // in the quantity's units (kCovariance: relative; kDiscrete: 0/1)
  float max_normalized{0.0F};  // what the tolerance applies to
  std::uint32_t step_of_max{0};
  std::uint32_t index_of_max{0};  // error-state index of the largest normalized entry
  std::uint32_t differing_steps{0};
  std::uint32_t failures{0};
  std::uint32_t first_failure_step{0};
};

[[nodiscard]] inline float tolerance(EstimateQuantity q) {
  switch (q) {
    case EstimateQuantity::kCovariance:
      return kCovarianceRelTolerance;
    case EstimateQuantity::kDiscrete:
      return 0.0F;
    default:
      return kNormalizedTolerance;
  }
}

// Angle of the rotation between two unit quaternions (rad), robust near zero.
[[nodiscard]] inline float attitude_angle(const estimation::Quatf& a, const estimation::Quatf& b) {
  const estimation::Quatf d = a.conjugate() * b;
  const float v = d.vec().norm();
  return 2.0F * std::atan2(v, std::fabs(d.w()));
}

// target (-) host as the filter's error state (small-angle local rotation).
[[nodiscard]] inline estimation::Vec16f error_state(const EstimateValues& target, const EstimateValues& host) {
  namespace err = estimation::err;
  estimation::Vec16f d;
  d.segment<3>(err::kPos) = target.x.position_m - host.x.position_m;
  d.segment<3>(err::kVel) = target.x.velocity_m_s - host.x.velocity_m_s;
  const estimation::Quatf q = host.x.attitude.conjugate() * target.x.attitude;
  d.segment<3>(err::kTheta) = (q.w() < 0.0F ? -2.0F : 2.0F) * q.vec();
  d.segment<3>(err::kGyroBias) = target.x.gyro_bias_rad_s - host.x.gyro_bias_rad_s;
  d.segment<3>(err::kAccelBias) = target.x.accel_bias_m_s2 - host.x.accel_bias_m_s2;
  d(err::kBaro) = target.x.baro_offset_m - host.x.baro_offset_m;
  return d;
}

class EstimatorComparison {
 public:
  void add(std::uint32_t step, const EstimateValues& target, const EstimateValues& host) {
    ++steps_;
    // While the host aligns its state is not an estimate yet (no covariance): the mode alone is
    // compared; the alignment's result is compared from the first running step on.
    if (host.mode != static_cast<std::uint32_t>(estimation::Mode::kRunning)) {
      if (target.mode != host.mode) {
        add_quantity(EstimateQuantity::kDiscrete, step, 1.0F, 1.0F, 0U);
      }
      return;
    }
    ++compared_steps_;
    const estimation::Vec16f d = error_state(target, host);
    std::array<float, kEstimateQuantities> diff{};
    std::array<float, kEstimateQuantities> norm{};
    std::array<std::uint32_t, kEstimateQuantities> index{};
    // The six state blocks: (first index, size).
    constexpr std::array<std::array<int, 2>, 6> kBlocks{{{0, 3}, {3, 3}, {6, 3}, {9, 3}, {12, 3}, {15, 1}}};
    for (std::size_t b = 0; b < kBlocks.size(); ++b) {
      const int first = kBlocks[b][0];
      const int n = kBlocks[b][1];
      diff[b] = b == static_cast<std::size_t>(EstimateQuantity::kAttitude)
                    ? attitude_angle(host.x.attitude, target.x.attitude)
                    : d.segment(first, n).cwiseAbs().maxCoeff();
      for (int i = first; i < first + n; ++i) {
        const float sigma = std::sqrt(std::fabs(host.p_diag[static_cast<std::size_t>(i)]));
        const float r = d(i) == 0.0F ? 0.0F : std::fabs(d(i)) / sigma;
        if (r > norm[b] || !std::isfinite(r)) {
          norm[b] = r;
          index[b] = static_cast<std::uint32_t>(i);
        }
      }
    }
    constexpr auto kCov = static_cast<std::size_t>(EstimateQuantity::kCovariance);
    for (std::size_t i = 0; i < target.p_diag.size(); ++i) {
      const float h = std::fabs(host.p_diag[i]);
      const float dp = std::fabs(target.p_diag[i] - host.p_diag[i]);
      const float r = dp == 0.0F ? 0.0F : dp / h;
      if (r > norm[kCov] || !std::isfinite(r)) {
        norm[kCov] = r;
        index[kCov] = static_cast<std::uint32_t>(i);
      }
    }
    diff[kCov] = norm[kCov];
    constexpr auto kDisc = static_cast<std::size_t>(EstimateQuantity::kDiscrete);
    norm[kDisc] = (target.mode == host.mode && target.accepted_total == host.accepted_total &&
                   target.rejected_total == host.rejected_total)
                      ? 0.0F
                      : 1.0F;
    diff[kDisc] = norm[kDisc];
    for (std::size_t q = 0; q < kEstimateQuantities; ++q) {
      add_quantity(static_cast<EstimateQuantity>(q), step, diff[q], norm[q], index[q]);
    }
  }
  [[nodiscard]] const QuantityStats& stats(EstimateQuantity q) const { return stats_[static_cast<std::size_t>(q)]; }
  [[nodiscard]] std::uint32_t steps() const { return steps_; }
  [[nodiscard]] std::uint32_t total_failures() const {
    std::uint32_t n = 0;
    for (const QuantityStats& s : stats_) {
      n += s.failures;
    }
    return n;
  }
  [[nodiscard]] std::uint32_t compared_steps() const { return compared_steps_; }
  [[nodiscard]] bool passed() const { return compared_steps_ > 0U && total_failures() == 0U; }

 private:
  void add_quantity(EstimateQuantity quantity, std::uint32_t step, float diff, float norm, std::uint32_t index) {
    QuantityStats& s = stats_[static_cast<std::size_t>(quantity)];
    const bool finite = std::isfinite(diff) && std::isfinite(norm);
    if (!finite || diff > 0.0F) {
      ++s.differing_steps;
    }
    s.max_diff = finite ? std::max(s.max_diff, diff) : INFINITY;
    if (!finite || norm > s.max_normalized) {
      s.max_normalized = finite ? norm : INFINITY;
      s.step_of_max = step;
      s.index_of_max = index;
    }
    if (!finite || norm > tolerance(quantity)) {
      if (s.failures == 0U) {
        s.first_failure_step = step;
      }
      ++s.failures;
    }
  }

  std::array<QuantityStats, kEstimateQuantities> stats_{};
  std::uint32_t steps_{0};
  std::uint32_t compared_steps_{0};
};

}  // namespace windhover::boards::equivalence
