#include "tools/faultbridge/fault_model.hpp"

#include <algorithm>
#include <cstdio>

namespace windhover::tools::faultbridge {

std::uint16_t data_type_id_of(std::uint32_t can_id) {
  if ((can_id & 0x80U) != 0U) {
    return static_cast<std::uint16_t>((can_id >> 16U) & 0xFFU);  // service
  }
  if ((can_id & 0x7FU) == 0U) {
    return static_cast<std::uint16_t>((can_id >> 8U) & 3U);  // anonymous message
  }
  return static_cast<std::uint16_t>((can_id >> 8U) & 0xFFFFU);
}

std::uint8_t source_node_of(std::uint32_t can_id) { return static_cast<std::uint8_t>(can_id & 0x7FU); }

FaultModel::FaultModel(const FaultSpec& spec, const Selector& selector, std::uint64_t seed)
    : spec_(spec), selector_(selector) {
  // Two independent streams: one direction's traffic never shifts the other's faults.
  state_[0].rng.seed(seed * 2U + 1U);
  state_[1].rng.seed(seed * 2U + 2U);
  if (spec_.corrupt_kinds.empty()) {
    spec_.corrupt_kinds = {CorruptKind::kPayload};
  }
}

double FaultModel::uniform(std::mt19937_64& rng) {
  // 53 random bits -> [0, 1): the same on every platform (std::uniform_real_distribution is not).
  return static_cast<double>(rng() >> 11U) * 0x1.0p-53;
}

bool FaultModel::matches(Direction from, const hal::CanFrame& frame, std::uint64_t t_us) const {
  if ((from == Direction::kAToB && !selector_.a_to_b) || (from == Direction::kBToA && !selector_.b_to_a)) {
    return false;
  }
  if (t_us < selector_.start_us || t_us >= selector_.end_us) {
    return false;
  }
  if (selector_.source_node_id >= 0 && source_node_of(frame.id) != selector_.source_node_id) {
    return false;
  }
  if (!selector_.data_type_ids.empty() && std::find(selector_.data_type_ids.begin(), selector_.data_type_ids.end(),
                                                    data_type_id_of(frame.id)) == selector_.data_type_ids.end()) {
    return false;
  }
  return true;
}

void FaultModel::emit(State& s, const hal::CanFrame& frame, std::uint64_t release_us, std::vector<Scheduled>& out) {
  release_us = std::max(release_us, s.last_release_us);  // delay and jitter keep the order
  s.last_release_us = release_us;
  out.push_back(Scheduled{frame, release_us});
  ++s.counters.forwarded;
}

void FaultModel::event(std::uint64_t t_us, Direction d, const char* what, const hal::CanFrame& frame) {
  if (!record_events_) {
    return;
  }
  char line[96];
  int n = std::snprintf(line, sizeof line, "%llu %s %s %08X#", static_cast<unsigned long long>(t_us),
                        d == Direction::kAToB ? "a2b" : "b2a", what, static_cast<unsigned>(frame.id));
  for (std::size_t i = 0; i < frame.dlc && n > 0 && static_cast<std::size_t>(n) + 3 < sizeof line; ++i) {
    n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), "%02X", frame.data[i]);
  }
  events_.emplace_back(line);
}

std::vector<std::string> FaultModel::take_events() {
  std::vector<std::string> e;
  e.swap(events_);
  return e;
}

void FaultModel::on_frame(Direction from, const hal::CanFrame& frame, std::uint64_t t_us, std::vector<Scheduled>& out) {
  State& s = state_[index(from)];
  ++s.counters.received;
  if (!matches(from, frame, t_us)) {
    emit(s, frame, t_us, out);  // at once, but behind anything delayed before it
    if (s.held) {               // the frame a reordered one waits for
      emit(s, s.held->frame, t_us, out);
      s.held.reset();
    }
    return;
  }
  const std::uint64_t release_us = t_us + spec_.delay_us;
  ++s.counters.matched;
  std::array<double, 8> u{};
  for (double& x : u) {
    x = uniform(s.rng);
  }
  const std::uint64_t jittered_us =
      release_us + static_cast<std::uint64_t>(u[7] * static_cast<double>(spec_.jitter_us));

  // Loss: per frame, or decided at a transfer's first frame for all of it.
  const bool start = frame.dlc >= 1 && (frame.data[frame.dlc - 1U] & 0x80U) != 0U;
  bool drop = false;
  bool in_burst = false;
  if (!spec_.per_transfer || start) {
    if (s.burst_left > 0) {
      --s.burst_left;
      in_burst = true;
      s.after_burst = s.burst_left == 0;
    } else if (s.after_burst) {
      s.after_burst = false;  // bursts are apart: this one is left to the random loss only
    } else if (u[1] < spec_.burst_start && spec_.burst_length > 0) {
      s.burst_left = spec_.burst_length - 1U;
      s.after_burst = s.burst_left == 0;
      ++s.counters.bursts;
      in_burst = true;
    }
    drop = in_burst || u[0] < spec_.loss;
    if (spec_.per_transfer) {
      s.transfer_dropped[frame.id] = drop;
      s.counters.transfers_lost += drop ? 1U : 0U;
    }
  } else {
    const auto it = s.transfer_dropped.find(frame.id);
    drop = it != s.transfer_dropped.end() && it->second;
  }
  if (drop) {
    ++s.counters.lost;
    s.counters.lost_in_bursts += in_burst ? 1U : 0U;
    event(t_us, from, in_burst ? "burst_loss" : "loss", frame);
    return;
  }

  hal::CanFrame f = frame;
  if (u[4] < spec_.corrupt && f.dlc >= 1) {
    const std::size_t pick = std::min(spec_.corrupt_kinds.size() - 1U,
                                      static_cast<std::size_t>(u[5] * static_cast<double>(spec_.corrupt_kinds.size())));
    CorruptKind kind = spec_.corrupt_kinds[pick];
    if (f.dlc < 2 && (kind == CorruptKind::kPayload || kind == CorruptKind::kTruncate)) {
      kind = CorruptKind::kToggle;  // a tail byte alone has no payload to flip or cut
    }
    std::uint8_t& tail = f.data[f.dlc - 1U];
    switch (kind) {
      case CorruptKind::kPayload: {
        const auto bit = static_cast<unsigned>(u[6] * static_cast<double>((f.dlc - 1U) * 8U));
        f.data[bit / 8U] = static_cast<std::uint8_t>(f.data[bit / 8U] ^ (1U << (bit % 8U)));
        break;
      }
      case CorruptKind::kToggle:
        tail = static_cast<std::uint8_t>(tail ^ 0x20U);
        break;
      case CorruptKind::kTruncate: {
        const auto cut = 1U + static_cast<unsigned>(u[6] * static_cast<double>(f.dlc - 1U));  // 1..dlc-1
        const std::uint8_t t = tail;
        f.dlc = static_cast<std::uint8_t>(f.dlc - std::min<unsigned>(cut, f.dlc - 1U));
        f.data[f.dlc - 1U] = t;
        break;
      }
      case CorruptKind::kTransferId: {
        const auto shift = 1U + static_cast<unsigned>(u[6] * 31.0);  // 1..31: always another id
        tail = static_cast<std::uint8_t>((tail & 0xE0U) | ((tail + shift) & 0x1FU));
        break;
      }
    }
    ++s.counters.corrupted[static_cast<std::size_t>(kind)];
    event(t_us, from, kCorruptKindNames[static_cast<std::size_t>(kind)], f);
  }

  if (u[3] < spec_.reorder && !s.held) {
    s.held = Scheduled{f, jittered_us};
    s.held_since_us = t_us;
    ++s.counters.reordered;
    event(t_us, from, "reorder", f);
    return;
  }
  emit(s, f, jittered_us, out);
  if (u[2] < spec_.duplicate) {
    emit(s, f, jittered_us, out);
    ++s.counters.duplicated;
    event(t_us, from, "duplicate", f);
  }
  if (s.held) {
    emit(s, s.held->frame, jittered_us, out);
    s.held.reset();
  }
}

void FaultModel::on_time(Direction from, std::uint64_t t_us, std::vector<Scheduled>& out) {
  State& s = state_[index(from)];
  if (s.held && t_us - s.held_since_us >= kMaxHoldUs) {
    emit(s, s.held->frame, std::max(s.held->release_us, t_us), out);
    s.held.reset();
  }
}

void FaultModel::flush(Direction from, std::uint64_t t_us, std::vector<Scheduled>& out) {
  State& s = state_[index(from)];
  if (s.held) {
    emit(s, s.held->frame, t_us, out);
    s.held.reset();
  }
}

}  // namespace windhover::tools::faultbridge
