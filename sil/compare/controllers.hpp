// The controllers windhover-compare flies, all behind sil::FlightController:
//
//   asmc-dob  the paper's adaptive sliding-mode control with the disturbance observer: the paper's
//             gains (gains/paper.json) on the paper scenario, the bounded-adaptation sets
//             (gains/<airframe>.json) everywhere else
//   asmc      the same gains with observer.enabled = false (the estimates are still computed and
//             reported, never compensated)
//   smc       classic sliding mode on the same surfaces (c1, c2, h, epsilon, sw): no adaptation
//             (rho = gamma = 0, projection off), no observer, theta_hat fixed at the nominal inertia
//             and a fixed switching gain eta that dominates the disturbance bound
//             (smc_switching_gains()), with the gain set's boundary layer epsilon
//   smc-bl    the same with the boundary layer widened to epsilon * eta / eta0, so that the gain
//             inside it, eta/epsilon, is the gain set's eta0/epsilon: the usual cure for chattering
//             without an observer (Slotine's boundary layer), paid for by a wider band |S| < epsilon
//             in which the sliding condition is not enforced
//   pid       control::PidCascade, the PX4-style cascade, gains pid/<airframe>.json
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "firmware/control/controller_config.hpp"
#include "firmware/control/vehicle_params.hpp"

namespace windhover::sil {

enum class ControllerKind : std::uint8_t { kAsmcDob = 0, kAsmc = 1, kSmc = 2, kSmcBoundaryLayer = 3, kPid = 4 };

inline constexpr std::array<ControllerKind, 5> kAllControllers{ControllerKind::kAsmcDob, ControllerKind::kAsmc,
                                                               ControllerKind::kSmc, ControllerKind::kSmcBoundaryLayer,
                                                               ControllerKind::kPid};
inline constexpr std::array<const char*, 5> kControllerNames{"asmc-dob", "asmc", "smc", "smc-bl", "pid"};

[[nodiscard]] const char* controller_name(ControllerKind kind);
[[nodiscard]] const char* controller_description(ControllerKind kind);
// Throws std::invalid_argument naming the allowed values.
[[nodiscard]] ControllerKind parse_controller(const std::string& name);

// asmc: the gain set with the observer's compensation off.
[[nodiscard]] control::ControllerConfig without_observer(const control::ControllerConfig& base);

// The fixed switching gains of smc, per channel (roll, pitch, yaw in N m; z, x, y in N): an upper
// bound of the generalized disturbance |F_i| (eq. 6) that channel meets in the campaign, so that
// the sliding condition S*dS < 0 holds outside the boundary layer without adaptation
// (docs/equations.md section 3, with eta* = eta). paper: eq. 35's bound; else from the airframe, see the
// definition for the arithmetic.
[[nodiscard]] std::array<float, 6> smc_switching_gains(const control::VehicleParams<double>& airframe,
                                                       bool paper_scenario);

// smc: `base` with adaptation and observer off, theta_hat = nominal inertia, eta_hat = eta; with
// widen_boundary_layer (smc-bl) each epsilon is scaled by eta/eta0 of the base set.
[[nodiscard]] control::ControllerConfig classic_smc(const control::ControllerConfig& base,
                                                    const std::array<float, 6>& eta, bool widen_boundary_layer);

}  // namespace windhover::sil
