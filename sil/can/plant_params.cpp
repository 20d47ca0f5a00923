#include "sil/can/plant_params.hpp"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <type_traits>

#include "firmware/protocol/crc.hpp"

namespace windhover::sil {

namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// f(index, field) for field `index` of a set.
template <typename Set, typename F>
void at_index(Set& s, std::size_t index, F&& f) {
  std::size_t i = 0;
  for_each_plant_param_field(
      s, [&](PlantParamGroup /*g*/, const char* /*key*/, auto& field, double /*min*/, double /*max*/) {
        if (i++ == index) {
          f(field);
        }
      });
}

dronecan::ParamValue to_param_value(app::ParamKind kind, double v) {
  return kind == app::ParamKind::kReal ? dronecan::ParamValue::of_real(static_cast<float>(v))
                                       : dronecan::ParamValue::of_integer(static_cast<std::int64_t>(v));
}

}  // namespace

PlantParamApply plant_param_apply(PlantParamGroup group, std::string_view key) {
  switch (group) {
    case PlantParamGroup::kSensor:
      // Rates and latencies set the schedule and the pending queues' order; the turn-on biases
      // (and the calibration residual that bounds the accelerometer's) are drawn once at turn-on,
      // the world field is made at construction (RawSensorModel::retune).
      return ends_with(key, ".rate_hz") || ends_with(key, ".latency_s") || ends_with(key, "_turn_on_bias_max_rad_s") ||
                     ends_with(key, "_turn_on_bias_max_m_s2") || key == "imu.accel_calibration_residual_max_m_s2" ||
                     key == "mag.field_strength_gauss" || key == "mag.inclination_rad" || key == "mag.declination_rad"
                 ? PlantParamApply::kOnRestart
                 : PlantParamApply::kLive;
    case PlantParamGroup::kStateNoise:  // the harness's SensorModel takes it at construction
    case PlantParamGroup::kMismatch:    // the harness's truth parameters (the plant's, the ESCs')
      return PlantParamApply::kOnRestart;
    case PlantParamGroup::kEsc:
      return PlantParamApply::kLive;  // EscEmulator::configure, and the node's status rate
  }
  return PlantParamApply::kOnRestart;
}

control::ConfigIssue validate(const PlantParamSet& s) {
  control::ConfigIssue issue =
      control::check_fields(s.sensors, [](auto& p, auto&& f) { for_each_raw_sensor_field(p, f); });
  if (issue.ok()) {
    issue = control::check_fields(s.state_noise, [](auto& p, auto&& f) { for_each_sensor_noise_field(p, f); });
  }
  if (issue.ok()) {
    issue = control::check_fields(s.esc, [](auto& p, auto&& f) { for_each_esc_field(p, f); });
  }
  if (issue.ok()) {
    issue = control::check_fields(s.mismatch, [](auto& p, auto&& f) { for_each_mismatch_field(p, f); });
  }
  return issue;
}

PlantParamTable::PlantParamTable(const PlantParamSet& defaults)
    : defaults_(defaults), active_(defaults), staged_(defaults) {
  PlantParamSet copy = defaults;
  for_each_plant_param_field(copy, [this](PlantParamGroup g, const char* key, auto& field, double min, double max) {
    using Field = std::remove_reference_t<decltype(field)>;
    add(g, key, std::is_floating_point_v<Field> ? app::ParamKind::kReal : app::ParamKind::kInteger, min, max,
        static_cast<double>(field));
  });
}

void PlantParamTable::add(PlantParamGroup g, const char* key, app::ParamKind kind, double min, double max, double def) {
  if (count_ >= kCapacity) {
    ++overflow_;
    return;
  }
  PlantParamInfo& p = info_[count_];
  std::size_t n = 0;
  for (const char* c = kPlantParamGroupPrefixes[static_cast<std::size_t>(g)]; *c != '\0'; ++c) {
    p.name[n++] = *c;
  }
  p.key_offset = static_cast<std::uint8_t>(n);
  for (const char* c = key; *c != '\0' && n < app::kParamNameCapacity; ++c) {
    p.name[n++] = *c;
  }
  p.name[n] = '\0';
  p.name_length = static_cast<std::uint8_t>(n);
  p.group = g;
  p.kind = kind;
  p.apply = plant_param_apply(g, key);
  p.min = min;
  p.max = max;
  p.default_value = def;
  // The same names hash as the flight controller's table (firmware/app/params.hpp).
  dronecan::Crc64We crc = dronecan::Crc64We::extending(names_hash_);
  for (std::size_t k = 0; k < n; ++k) {
    crc.add(static_cast<std::uint8_t>(p.name[k]));
  }
  crc.add(static_cast<std::uint8_t>(kind));
  names_hash_ = crc.value();
  ++count_;
}

std::optional<std::size_t> PlantParamTable::find(std::string_view name) const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (info_[i].name_view() == name) {
      return i;
    }
  }
  return std::nullopt;
}

double PlantParamTable::read(const PlantParamSet& s, std::size_t index) {
  PlantParamSet copy = s;  // the lists take a mutable reference
  double out = 0.0;
  at_index(copy, index, [&out](auto& field) { out = static_cast<double>(field); });
  return out;
}

void PlantParamTable::write(PlantParamSet& s, std::size_t index, double value) {
  at_index(s, index, [value](auto& field) { field = static_cast<std::remove_reference_t<decltype(field)>>(value); });
}

app::ParamSetResult PlantParamTable::set(std::size_t index, app::ParamNumber number) {
  app::ParamSetResult r;
  if (index >= count_) {
    r.status = app::ParamSetStatus::kNoSuchParameter;
    return r;
  }
  const PlantParamInfo& p = info_[index];
  if (!app::ParamTable::type_fits(p.kind, number)) {
    r.status = app::ParamSetStatus::kWrongType;
    return r;
  }
  // The loaders' range check, on the list's key (without the group prefix).
  r.issue = control::check_range(p.key(), number.value, p.min, p.max);
  if (!r.issue.ok()) {
    r.status = app::ParamSetStatus::kOutOfRange;
    return r;
  }
  PlantParamSet candidate = staged_;
  write(candidate, index, number.value);
  r.issue = validate(candidate);
  if (!r.issue.ok()) {
    r.status = app::ParamSetStatus::kInvalidCombination;
    return r;
  }
  if (read(candidate, index) != read(staged_, index)) {
    staged_ = candidate;
    live_pending_ = live_pending_ || p.apply == PlantParamApply::kLive;
  }
  return r;
}

void PlantParamTable::commit_live() {
  for (std::size_t i = 0; i < count_; ++i) {
    if (info_[i].apply == PlantParamApply::kLive) {
      write(active_, i, read(staged_, i));
    }
  }
  live_pending_ = false;
}

void PlantParamTable::replace_at_start(const PlantParamSet& s) {
  active_ = s;
  staged_ = s;
  live_pending_ = false;
}

// ---- Stored form: the layout of firmware/app/param_record.hpp.

std::size_t encode_plant_params(const PlantParamTable& table, std::span<std::uint8_t> out) {
  const std::size_t n = table.size();
  const std::size_t size = app::param_record_bytes(n);
  if (out.size() < size) {
    return 0;
  }
  std::copy(app::kParamRecordMagic.begin(), app::kParamRecordMagic.end(), out.begin());
  app::detail::put_le(out, 4, app::kParamRecordVersion, 2);
  app::detail::put_le(out, 6, n, 2);
  app::detail::put_le(out, 8, table.names_hash(), 8);
  for (std::size_t i = 0; i < n; ++i) {
    const double v = table.value(i);
    const std::uint32_t word = table.info(i).kind == app::ParamKind::kReal
                                   ? std::bit_cast<std::uint32_t>(static_cast<float>(v))
                                   : static_cast<std::uint32_t>(v);
    app::detail::put_le(out, app::kParamRecordHeaderBytes + 4 * i, word, 4);
  }
  const std::size_t body = size - app::kParamRecordCrcBytes;
  app::detail::put_le(out, body, app::detail::record_crc(out.first(body)), 8);
  return size;
}

app::ParamRecordResult decode_plant_params(const PlantParamTable& table, std::span<const std::uint8_t> in,
                                           PlantParamSet& out) {
  using app::ParamRecordStatus;
  app::ParamRecordResult r;
  auto fail = [&r](ParamRecordStatus s) {
    r.status = s;
    return r;
  };
  const bool magic =
      in.size() >= 4 && std::equal(app::kParamRecordMagic.begin(), app::kParamRecordMagic.end(), in.begin());
  if (in.size() < app::kParamRecordHeaderBytes + app::kParamRecordCrcBytes) {
    return fail(in.size() >= 4 && !magic ? ParamRecordStatus::kNotAParamRecord : ParamRecordStatus::kTruncated);
  }
  if (!magic) {
    return fail(ParamRecordStatus::kNotAParamRecord);
  }
  if (app::detail::get_le(in, 4, 2) != app::kParamRecordVersion) {
    return fail(ParamRecordStatus::kUnsupportedVersion);
  }
  const auto count = static_cast<std::size_t>(app::detail::get_le(in, 6, 2));
  const std::size_t size = app::param_record_bytes(count);
  if (in.size() != size) {
    return fail(in.size() < size ? ParamRecordStatus::kTruncated : ParamRecordStatus::kOversized);
  }
  const std::size_t body = size - app::kParamRecordCrcBytes;
  if (app::detail::get_le(in, body, 8) != app::detail::record_crc(in.first(body))) {
    return fail(ParamRecordStatus::kCrcMismatch);
  }
  if (count != table.size()) {
    return fail(ParamRecordStatus::kCountMismatch);
  }
  if (app::detail::get_le(in, 8, 8) != table.names_hash()) {
    return fail(ParamRecordStatus::kNamesMismatch);
  }
  PlantParamSet candidate = out;
  for (std::size_t i = 0; i < count; ++i) {
    const auto word = static_cast<std::uint32_t>(app::detail::get_le(in, app::kParamRecordHeaderBytes + 4 * i, 4));
    const PlantParamInfo& p = table.info(i);
    double v = static_cast<double>(word);
    if (p.kind == app::ParamKind::kReal) {
      const float f = std::bit_cast<float>(word);
      v = f == static_cast<float>(p.default_value) ? p.default_value : static_cast<double>(f);
    }
    r.issue = control::check_range(p.key(), v, p.min, p.max);
    if (!r.issue.ok()) {
      return fail(ParamRecordStatus::kValueRejected);
    }
    PlantParamTable::write(candidate, i, v);
  }
  r.issue = validate(candidate);
  if (!r.issue.ok()) {
    return fail(ParamRecordStatus::kValueRejected);
  }
  out = candidate;
  return r;
}

bool load_plant_param_file(PlantParamTable& table, hal::posix::FileParamStorage& storage) {
  const char* path = storage.path().c_str();
  if (::access(storage.folder().c_str(), W_OK) != 0) {
    std::fprintf(stderr, "windhover-plant: --param-file %s: cannot write to its folder %s: %s\n", path,
                 storage.folder().c_str(), std::strerror(errno));
    return false;
  }
  const app::ParamLoadResult r = load_plant_params(table, storage);
  if (r.storage == hal::StorageResult::kEmpty) {
    std::fprintf(stderr, "windhover-plant: parameters: %s does not exist yet, using the defaults (SAVE writes it)\n",
                 path);
  } else if (r.storage == hal::StorageResult::kTooLarge) {
    std::fprintf(stderr,
                 "windhover-plant: parameters: %s is longer than any parameter record of this build (at most %zu "
                 "bytes); using the defaults (SAVE replaces the file)\n",
                 path, app::param_record_bytes(PlantParamTable::kCapacity));
  } else if (r.storage != hal::StorageResult::kOk) {
    std::fprintf(stderr, "windhover-plant: parameters: cannot read %s (%s: %s); using the defaults\n", path,
                 hal::to_string(r.storage), storage.describe_error().c_str());
  } else if (!r.record.ok()) {
    std::fprintf(stderr, "windhover-plant: parameters: %s is %s%s%s%s; using the defaults (SAVE replaces the file)\n",
                 path, app::to_string(r.record.status), r.record.issue.ok() ? "" : ": '", r.record.issue.key,
                 r.record.issue.ok() ? "" : "'");
  } else {
    int differ = 0;
    for (std::size_t i = 0; i < table.size(); ++i) {
      if (table.value(i) != table.info(i).default_value) {
        ++differ;
        std::fprintf(stderr, "windhover-plant: parameters: %s = %.9g (default %.9g)\n", table.info(i).name.data(),
                     table.value(i), table.info(i).default_value);
      }
    }
    std::fprintf(stderr, "windhover-plant: parameters loaded from %s: %zu parameters, %d differ from the defaults\n",
                 path, table.size(), differ);
  }
  return true;
}

// ---- Services.

dronecan::ParamGetSetResponse PlantParamServer::get_set(const dronecan::ParamGetSetRequest& m) {
  dronecan::ParamGetSetResponse r;
  std::optional<std::size_t> index;
  if (!m.name.empty()) {
    index = table_.find(m.name.view());
  } else if (m.index < table_.size()) {
    index = m.index;
  }
  if (!index) {
    return r;  // the empty response: no such parameter
  }
  const PlantParamInfo& p = table_.info(*index);
  if (!m.value.is_empty()) {
    std::optional<app::ParamNumber> n;
    if (m.value.tag == dronecan::ParamValue::Tag::kIntegerValue) {
      n = app::ParamNumber{app::ParamKind::kInteger, static_cast<double>(m.value.integer_value)};
    } else if (m.value.tag == dronecan::ParamValue::Tag::kRealValue) {
      n = app::ParamNumber{app::ParamKind::kReal, app::real_from_wire(m.value.real_value, p, table_.value(*index))};
    }
    // A refused value leaves the old one, which the answer carries.
    const double before = table_.value(*index);
    if (!n || !table_.set(*index, *n).ok()) {
      ++refusals_;
    } else if (p.apply == PlantParamApply::kOnRestart && table_.value(*index) != before) {
      std::fprintf(stderr, "windhover-plant: parameter %s = %.9g accepted: in force after a restart (SAVE keeps it)\n",
                   p.name.data(), table_.value(*index));
    }
  }
  r.value = to_param_value(p.kind, table_.value(*index));
  r.default_value = to_param_value(p.kind, p.default_value);
  if (p.kind == app::ParamKind::kReal) {
    r.min_value = dronecan::ParamNumericValue::of_real(static_cast<float>(p.min));
    r.max_value = dronecan::ParamNumericValue::of_real(static_cast<float>(p.max));
  } else {
    r.min_value = dronecan::ParamNumericValue::of_integer(static_cast<std::int64_t>(p.min));
    r.max_value = dronecan::ParamNumericValue::of_integer(static_cast<std::int64_t>(p.max));
  }
  (void)r.name.assign(p.name_view());
  return r;
}

std::int64_t PlantParamServer::run_opcode(bool armed) {
  if (storage_ == nullptr) {
    return kOpcodeErrorNoStorage;
  }
  if (armed) {
    return kOpcodeErrorArmed;  // armed since the request was taken
  }
  const bool save = opcode_ == dronecan::ParamExecuteOpcodeRequest::kOpcodeSave;
  const hal::StorageResult r = save ? save_plant_params(table_, *storage_) : storage_->erase();
  if (r == hal::StorageResult::kOk) {
    std::fprintf(stderr, "windhover-plant: parameters %s %s\n", save ? "saved to" : "erased from",
                 storage_->path().c_str());
    return 0;
  }
  std::fprintf(stderr, "windhover-plant: parameter %s of %s failed: %s (%s)\n", save ? "save" : "erase",
               storage_->path().c_str(), hal::to_string(r), storage_->describe_error().c_str());
  return kOpcodeErrorStorage;
}

dronecan::GetTransportStatsResponse PlantParamServer::transport_stats(const app::NodeTxCounters& tx,
                                                                      const dronecan::RxCounters& rx,
                                                                      const hal::CanErrorCounters& can) {
  dronecan::GetTransportStatsResponse r;
  r.transfers_tx = tx.transfers;
  r.transfers_rx = rx.delivered();
  r.transfer_errors = rx.total_rejections() + tx.encode_failures;
  (void)r.can_iface_stats.push_back(
      dronecan::CanIfaceStats{can.tx_ok, can.rx_ok, can.tx_dropped + can.tx_errors + can.rx_overflow + can.rx_errors});
  return r;
}

}  // namespace windhover::sil
