// Host side of the estimator's cross-target test: the recorded estimator stimulus replays
// bit-exactly through the host's own estimation::Eskf (so any difference the Cortex-M7 run shows
// comes from the target, not from the recording or the replay), the record codec round-trips,
// and the comparison rejects what it must reject.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "tests/boards/equivalence/estimator_stimulus.hpp"

namespace windhover::boards::equivalence {
namespace {

class FileSource {
 public:
  explicit FileSource(std::FILE* f) : f_(f) {}
  std::size_t read(std::span<std::uint8_t> out) { return std::fread(out.data(), 1, out.size(), f_); }

 private:
  std::FILE* f_;
};

TEST(EstimatorStimulus, ReplaysBitExactlyThroughTheHostFilter) {
  std::FILE* f = std::fopen(WINDHOVER_ESTIMATOR_STIMULUS_FILE, "rb");
  ASSERT_NE(f, nullptr) << "missing " << WINDHOVER_ESTIMATOR_STIMULUS_FILE;
  FileSource source(f);
  EstimatorStimulusReader<FileSource> reader(source);
  static estimation::Eskf eskf;
  ASSERT_EQ(reader.open(eskf), EstimatorReplayError::kNone);
  EstimatorComparison comparison;
  EstimatorRecord r;
  std::uint32_t step = 0;
  std::uint32_t gnss = 0;
  while (reader.next(r)) {
    eskf.add_imu(r.imu);
    if (r.has_baro) {
      eskf.add_baro(r.baro);
    }
    if (r.has_mag) {
      eskf.add_mag(r.mag);
    }
    if (r.has_gnss) {
      eskf.add_gnss(r.gnss);
      ++gnss;
    }
    comparison.add(step++, estimate_values(eskf), r.host);
  }
  std::fclose(f);
  EXPECT_EQ(reader.error(), EstimatorReplayError::kNone);
  EXPECT_EQ(step, reader.header().record_count);
  EXPECT_GT(gnss, 100U);
  EXPECT_TRUE(eskf.aligned());
  EXPECT_TRUE(comparison.passed());
  for (std::size_t i = 0; i < kEstimateQuantities; ++i) {
    EXPECT_EQ(comparison.stats(static_cast<EstimateQuantity>(i)).differing_steps, 0U) << kEstimateQuantityNames[i];
  }
}

TEST(EstimatorStimulus, RecordCodecRoundTrips) {
  EstimatorRecord a;
  a.imu.timestamp_us = 0x123456789AULL;
  a.imu.gyro_rad_s = {0.1F, -0.2F, 0.3F};
  a.has_gnss = true;
  a.gnss.fix_time_us = 0xABCDEF0123ULL;
  a.gnss.fix_type = hal::GnssFixType::k3D;
  a.gnss.satellites = 14;
  a.gnss.velocity_m_s = {1.0F, 2.0F, 3.0F};
  a.host.x.attitude = estimation::Quatf(0.5F, 0.5F, -0.5F, 0.5F);
  a.host.p_diag[15] = 7.0F;
  a.host.rejected_total = 3;
  std::array<std::uint32_t, kEstimatorRecordWords> words{};
  WordCursor w(words);
  code_record<true>(a, w);
  ASSERT_TRUE(w.ok());
  ASSERT_EQ(w.used(), kEstimatorRecordWords);
  EstimatorRecord b;
  WordCursor rd(words);
  code_record<false>(b, rd);
  EXPECT_EQ(b.imu.timestamp_us, a.imu.timestamp_us);
  EXPECT_EQ(b.imu.gyro_rad_s, a.imu.gyro_rad_s);
  EXPECT_TRUE(b.has_gnss);
  EXPECT_FALSE(b.has_baro);
  EXPECT_EQ(b.gnss.fix_time_us, a.gnss.fix_time_us);
  EXPECT_EQ(b.gnss.fix_type, a.gnss.fix_type);
  EXPECT_EQ(b.gnss.satellites, a.gnss.satellites);
  EXPECT_EQ(b.gnss.velocity_m_s, a.gnss.velocity_m_s);
  EXPECT_EQ(b.host.x.attitude.coeffs(), a.host.x.attitude.coeffs());
  EXPECT_EQ(b.host.p_diag, a.host.p_diag);
  EXPECT_EQ(b.host.rejected_total, 3U);
}

TEST(EstimatorStimulus, ComparisonRejectsWhatItMust) {
  EstimateValues host;
  host.mode = static_cast<std::uint32_t>(estimation::Mode::kRunning);
  host.x.position_m = {1.0F, 2.0F, 3.0F};
  host.p_diag.fill(1.0e-2F);  // sigma 0.1 in every unit
  EstimatorComparison same;
  same.add(0, host, host);
  EXPECT_TRUE(same.passed());

  EstimatorComparison small;  // libm-sized differences pass
  EstimateValues t = host;
  t.x.position_m.x() += 2.0e-6F;
  t.p_diag[3] *= 1.00001F;
  small.add(0, t, host);
  EXPECT_TRUE(small.passed());

  EstimatorComparison off;  // a fifth of sigma, a gate decision, a NaN, 10 % of P: fail
  t = host;
  t.x.position_m.y() += 0.02F;
  off.add(0, t, host);
  t = host;
  t.x.attitude = estimation::Quatf(Eigen::AngleAxisf(2.0e-2F, estimation::Vec3f::UnitZ()));
  off.add(1, t, host);
  t = host;
  t.rejected_total = 1;
  off.add(2, t, host);
  t = host;
  t.p_diag[0] = NAN;
  off.add(3, t, host);
  t = host;
  t.p_diag[4] *= 1.1F;
  off.add(4, t, host);
  EXPECT_EQ(off.stats(EstimateQuantity::kPosition).failures, 1U);
  EXPECT_EQ(off.stats(EstimateQuantity::kAttitude).failures, 1U);
  EXPECT_EQ(off.stats(EstimateQuantity::kAttitude).index_of_max, 8U);
  EXPECT_EQ(off.stats(EstimateQuantity::kDiscrete).failures, 1U);
  EXPECT_EQ(off.stats(EstimateQuantity::kCovariance).failures, 2U);
  EXPECT_FALSE(off.passed());

  // While aligning only the mode counts.
  EstimateValues aligning;
  aligning.mode = static_cast<std::uint32_t>(estimation::Mode::kAligning);
  EstimateValues other = aligning;
  other.x.position_m.x() = 5.0F;
  EstimatorComparison during;
  during.add(0, other, aligning);
  EXPECT_EQ(during.total_failures(), 0U);
  EXPECT_EQ(during.compared_steps(), 0U);
  other.mode = static_cast<std::uint32_t>(estimation::Mode::kRunning);
  during.add(1, other, aligning);
  EXPECT_EQ(during.stats(EstimateQuantity::kDiscrete).failures, 1U);
}

}  // namespace
}  // namespace windhover::boards::equivalence
