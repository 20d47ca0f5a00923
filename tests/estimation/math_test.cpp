// The estimator's building blocks: rotations, the heading measurement and its Jacobian, the ISA
// height, the state history, the gate.
#include <gtest/gtest.h>

#include <random>

#include "firmware/estimation/alignment.hpp"
#include "firmware/estimation/atmosphere.hpp"
#include "firmware/estimation/delayed_buffer.hpp"
#include "firmware/estimation/gating.hpp"
#include "firmware/estimation/mag_heading.hpp"
#include "firmware/estimation/quaternion.hpp"

namespace windhover::estimation {
namespace {

TEST(Rotation, ExpLogRoundTripAndEuler) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.5F, 1.5F);
  for (int i = 0; i < 200; ++i) {
    const Vec3f theta(u(rng), u(rng), u(rng));
    const Vec3f back = quat_log(quat_exp(theta));
    EXPECT_LT((back - theta).norm(), 2e-5F);
    const float roll = u(rng), pitch = 0.9F * u(rng), yaw = 2.0F * u(rng);
    const Vec3f e = euler_zyx(quat_from_euler_zyx(roll, pitch, yaw));
    EXPECT_NEAR(e.x(), roll, 1e-4F);
    EXPECT_NEAR(e.y(), pitch, 1e-4F);
    EXPECT_NEAR(e.z(), wrap_pi(yaw), 1e-4F);
  }
  EXPECT_LT((quat_log(quat_exp(Vec3f(1e-6F, -2e-6F, 3e-7F))) - Vec3f(1e-6F, -2e-6F, 3e-7F)).norm(), 1e-9F);
  EXPECT_NEAR(wrap_pi(3.5F), 3.5F - 6.2831853F, 1e-5F);
  EXPECT_NEAR(wrap_pi(-3.5F), -3.5F + 6.2831853F, 1e-5F);
}

// The yaw Jacobian against a finite difference of yaw(R Exp(dtheta)).
TEST(Rotation, YawJacobianMatchesFiniteDifference) {
  const Quatf q = quat_from_euler_zyx(0.3F, -0.2F, 1.1F);
  const Vec3f H = yaw_jacobian_local(q.toRotationMatrix());
  for (int k = 0; k < 3; ++k) {
    Vec3f d = Vec3f::Zero();
    d(k) = 1e-3F;
    const float plus = euler_zyx(q * quat_exp(d)).z();
    const float minus = euler_zyx(q * quat_exp(-d)).z();
    EXPECT_NEAR((plus - minus) / 2e-3F, H(k), 1e-3F) << "axis " << k;
  }
}

// Heading of a known field: nose north, west, and with declination; tilt-compensated.
TEST(MagHeading, KnownCases) {
  const float decl = 0.1F;
  const Vec3f field_world(0.2F * std::cos(-decl), 0.2F * std::sin(-decl), -0.45F);
  for (const float yaw : {0.0F, 1.5707963F, -2.5F}) {
    for (const float roll : {0.0F, 0.3F}) {
      const float pitch = -0.2F;
      const Quatf q = quat_from_euler_zyx(roll, pitch, yaw);
      const Vec3f body = q.conjugate() * field_world;
      EXPECT_NEAR(wrap_pi(mag_heading_rad(body, roll, pitch, decl) - yaw), 0.0F, 1e-5F);
    }
  }
}

// The heading measurement levelled with an erroneous estimate: y = psi_meas(est tilt) - psi_est
// against H dtheta, for small local errors (the truth is the estimate times Exp(dtheta)).
TEST(MagHeading, JacobianMatchesFiniteDifference) {
  const float decl = 0.08F;
  const Vec3f field_world(0.2F * std::cos(-decl), 0.2F * std::sin(-decl), -0.45F);
  const Quatf q_est = quat_from_euler_zyx(0.07F, -0.05F, 0.5F);
  Eigen::Matrix<float, 1, 3> H;
  for (int k = 0; k < 3; ++k) {
    Vec3f d = Vec3f::Zero();
    d(k) = 2e-3F;
    const Quatf q_true = q_est * quat_exp(d);
    const Vec3f body = q_true.conjugate() * field_world;
    ASSERT_TRUE(mag_heading_jacobian(q_est.toRotationMatrix(), body, H));
    const Vec3f e = euler_zyx(q_est);
    const float y = wrap_pi(mag_heading_rad(body, e.x(), e.y(), decl) - e.z());
    EXPECT_NEAR(y, H.dot(d.transpose()), 0.03F * 2e-3F + 2e-5F) << "axis " << k;
  }
  // A vertical field has no heading.
  EXPECT_FALSE(mag_heading_jacobian(Mat3f::Identity(), Vec3f(0.0F, 0.0F, -0.5F), H));
}

// The row the filter fuses, evaluated at the prediction (docs/estimator.md, 4.4): it linearizes the
// same measurement (finite difference as above), and a field error that turns the measured heading
// (horizontal, across the field) does not turn the row; with the row taken from the sample it
// does, by V/H times the heading change, which correlates the gain with the innovation (the static
// divergence of section 4.4).
TEST(MagHeading, PredictedJacobianLinearizesAndIgnoresHeadingNoise) {
  const float decl = 0.08F;
  const Vec3f field_world(0.2F * std::cos(-decl), 0.2F * std::sin(-decl), -0.45F);
  const Quatf q_est = quat_from_euler_zyx(0.07F, -0.05F, 0.5F);
  const Mat3f R = q_est.toRotationMatrix();
  const Vec3f e = euler_zyx(q_est);
  Eigen::Matrix<float, 1, 3> H;
  for (int k = 0; k < 3; ++k) {
    Vec3f d = Vec3f::Zero();
    d(k) = 2e-3F;
    const Vec3f body = (q_est * quat_exp(d)).conjugate() * field_world;
    ASSERT_TRUE(mag_heading_jacobian_predicted(R, body, decl, H));
    const float y = wrap_pi(mag_heading_rad(body, e.x(), e.y(), decl) - e.z());
    EXPECT_NEAR(y, H.dot(d.transpose()), 0.03F * 2e-3F + 2e-5F) << "axis " << k;
  }
  // 4 mgauss across the horizontal field, in the world frame: the heading moves by 0.02 rad.
  const Vec3f across_w(std::sin(-decl), -std::cos(-decl), 0.0F);
  const Vec3f body_clean = q_est.conjugate() * field_world;
  const Vec3f body_noisy = q_est.conjugate() * (field_world + 0.004F * across_w);
  Eigen::Matrix<float, 1, 3> H_clean, H_noisy, H_sample_clean, H_sample_noisy;
  ASSERT_TRUE(mag_heading_jacobian_predicted(R, body_clean, decl, H_clean));
  ASSERT_TRUE(mag_heading_jacobian_predicted(R, body_noisy, decl, H_noisy));
  ASSERT_TRUE(mag_heading_jacobian(R, body_clean, H_sample_clean));
  ASSERT_TRUE(mag_heading_jacobian(R, body_noisy, H_sample_noisy));
  EXPECT_GT(
      std::fabs(mag_heading_rad(body_noisy, e.x(), e.y(), decl) - mag_heading_rad(body_clean, e.x(), e.y(), decl)),
      0.015F);
  EXPECT_LT((H_noisy - H_clean).norm(), 1e-3F);                // only V/H, to second order
  EXPECT_LT((H_clean - H_sample_clean).norm(), 1e-4F);         // the same row without noise
  EXPECT_GT((H_sample_noisy - H_sample_clean).norm(), 0.03F);  // ~ V/H x 0.02 rad
  EXPECT_FALSE(mag_heading_jacobian_predicted(Mat3f::Identity(), Vec3f(0.0F, 0.0F, -0.5F), decl, H));
}

TEST(Atmosphere, IsaHeight) {
  EXPECT_NEAR(isa_height_m(101325.0F), 0.0F, 1e-3F);
  EXPECT_NEAR(isa_height_m(89874.6F), 1000.0F, 0.5F);  // ISA table: 1000 m, 898.746 hPa
  EXPECT_NEAR(isa_height_m(isa_pressure_Pa(400.0F)), 400.0F, 0.01F);
  // About 8.4 m per hPa at sea level: the 0.1 m baro noise is about 1.2 Pa.
  EXPECT_NEAR(isa_height_m(101313.0F), 1.0F, 0.01F);
}

TEST(StateHistory, InterpolatesRejectsTooOldAndShifts) {
  StateHistory<4> h;
  h.reset(5000);
  EXPECT_EQ(h.size(), 0U);
  StateSnapshot out;
  EXPECT_FALSE(h.lookup(0, out));
  for (std::uint64_t t = 0; t <= 30000; t += 1000) {
    StateSnapshot s;
    s.time_us = t;
    s.position_m = Vec3f(static_cast<float>(t) * 1e-3F, 0.0F, 0.0F);
    s.attitude = quat_exp(Vec3f(0.0F, 0.0F, static_cast<float>(t) * 1e-5F));
    h.record(s);  // kept every 5 ms only
  }
  ASSERT_EQ(h.size(), 4U);
  EXPECT_EQ(h.newest().time_us, 30000U);
  EXPECT_EQ(h.oldest().time_us, 15000U);
  EXPECT_FALSE(h.lookup(14999, out));
  ASSERT_TRUE(h.lookup(17500, out));
  EXPECT_NEAR(out.position_m.x(), 17.5F, 1e-4F);
  EXPECT_NEAR(quat_log(out.attitude).z(), 0.175F, 1e-5F);
  h.shift(Vec3f(1.0F, 2.0F, 3.0F), Vec3f::Zero(), quat_exp(Vec3f(0.0F, 0.0F, 0.1F)));
  ASSERT_TRUE(h.lookup(20000, out));
  EXPECT_NEAR(out.position_m.x(), 21.0F, 1e-4F);
  EXPECT_NEAR(out.position_m.z(), 3.0F, 1e-6F);
  EXPECT_NEAR(quat_log(out.attitude).z(), 0.3F, 1e-5F);
}

TEST(Gate, RatioAndNan) {
  EXPECT_TRUE(gate(8.9F, 9.0F).accepted);
  EXPECT_FALSE(gate(9.1F, 9.0F).accepted);
  EXPECT_NEAR(gate(4.5F, 9.0F).test_ratio, 0.5F, 1e-6F);
  EXPECT_FALSE(gate(std::nanf(""), 9.0F).accepted);
  SensorGateStats st;
  st.record(gate(20.0F, 9.0F), 100);
  st.record(gate(20.0F, 9.0F), 200);
  EXPECT_EQ(st.rejected, 2U);
  EXPECT_EQ(st.rejecting_since_us, 100U);
  st.record(gate(1.0F, 9.0F), 300);
  EXPECT_EQ(st.rejecting_since_us, 0U);
  EXPECT_EQ(st.last_accepted_us, 300U);
}

}  // namespace
}  // namespace windhover::estimation

#include "hal/sensor_input.hpp"

namespace windhover::estimation {
namespace {

// A board's sensor queue as the contracts expect it: next() hands out the oldest sample once.
template <typename Sample, std::size_t N>
struct SampleQueue {
  std::array<Sample, N> items{};
  std::size_t head{0};
  std::size_t count{0};
  bool push(const Sample& s) {
    if (count == N) {
      return false;
    }
    items[(head + count) % N] = s;
    ++count;
    return true;
  }
  bool next(Sample& out) {
    if (count == 0) {
      return false;
    }
    out = items[head];
    head = (head + 1) % N;
    --count;
    return true;
  }
};

static_assert(hal::ImuInput<SampleQueue<hal::ImuSample, 8>>);
static_assert(hal::BaroInput<SampleQueue<hal::BaroSample, 4>>);
static_assert(hal::MagInput<SampleQueue<hal::MagSample, 4>>);
static_assert(hal::GnssInput<SampleQueue<hal::GnssSample, 2>>);
static_assert(hal::ExtPositionInput<SampleQueue<hal::ExtPositionSample, 4>>);
static_assert(!hal::ImuInput<SampleQueue<hal::BaroSample, 4>>);

TEST(SensorContracts, QueueDrainsOldestFirstOnce) {
  SampleQueue<hal::ImuSample, 2> q;
  hal::ImuSample s;
  s.sequence = 1;
  EXPECT_TRUE(q.push(s));
  s.sequence = 2;
  EXPECT_TRUE(q.push(s));
  EXPECT_FALSE(q.push(s));
  hal::ImuSample out;
  ASSERT_TRUE(q.next(out));
  EXPECT_EQ(out.sequence, 1U);
  ASSERT_TRUE(q.next(out));
  EXPECT_EQ(out.sequence, 2U);
  EXPECT_FALSE(q.next(out));
}

}  // namespace
}  // namespace windhover::estimation
