#include "sil/can/plant_ulog.hpp"

#include "firmware/log/param_log.hpp"
#include "hal/linux/ulog_fields.hpp"

namespace windhover::sil {

namespace {

// The ESCs' side of a step: the RawCommand each holds, the controller's arming, the counters.
template <typename Visitor>
void for_each_esc_column(const EscEmulator& escs, Visitor&& v) {
  static constexpr std::array<const char*, 4> kRaw{"esc1", "esc2", "esc3", "esc4"};
  for (std::size_t i = 0; i < 4; ++i) v(kRaw[i], escs.raw_command()[i]);
  v("armed", static_cast<std::uint8_t>(escs.armed()));
  const EscCounters& c = escs.counters();
  v("commands", static_cast<std::uint32_t>(c.commands));
  v("short_commands", static_cast<std::uint32_t>(c.short_commands));
  v("negative_commands", static_cast<std::uint32_t>(c.negative_commands));
  v("timeouts", static_cast<std::uint32_t>(c.timeouts));
  v("undecodable_commands", static_cast<std::uint32_t>(c.undecodable_commands));
}

// One esc.Status (docs/dronecan.md), as the ESC emulator filled it (the bus carries voltage,
// current and temperature as float16).
template <typename Visitor>
void for_each_status_field(const dronecan::EscStatus& s, Visitor&& v) {
  v("esc_index", s.esc_index);
  v("error_count", s.error_count);
  v("voltage_V", s.voltage);
  v("current_A", s.current);
  v("temperature_K", s.temperature);
  v("rpm", s.rpm);
  v("power_rating_pct", s.power_rating_pct);
}

template <typename Visitor>
void for_each_body_rate(const PlantState& x, Visitor&& v) {
  static constexpr std::array<const char*, 3> kRate{"p_rad_s", "q_rad_s", "r_rad_s"};
  for (std::size_t i = 0; i < 3; ++i) v(kRate[i], x.body_rate_rad_s(static_cast<Eigen::Index>(i)));
}

template <typename Visitor>
void for_each_timing_field(std::uint64_t wait_ns, std::uint64_t step_ns, bool held, Visitor&& v) {
  v("wait_ns", wait_ns);
  v("step_ns", step_ns);
  v("held", static_cast<std::uint8_t>(held));
}

// The ULog field list of a column list (hal/linux/ulog_fields.hpp), with the plant's seconds as
// doubles.
struct FieldList : hal::posix::UlogFieldList {
  using UlogFieldList::operator();
  void operator()(const char* name, PlantSeconds) { add("double", name); }
};

// The CSV's text of a column: t_s to the microsecond, the doubles with 9 significant digits
// (which read back within half a unit of the ninth: tests/log/check_ulog.mjs --digits 9).
struct CsvRow {
  std::FILE* f;
  bool first{true};
  void sep() {
    if (!first) std::fputc(',', f);
    first = false;
  }
  void operator()(const char*, std::uint32_t v) {
    sep();
    std::fprintf(f, "%u", v);
  }
  void operator()(const char*, PlantSeconds t) {
    sep();
    std::fprintf(f, "%.6f", t.value);
  }
  void operator()(const char*, double v) {
    sep();
    std::fprintf(f, "%.9g", v);
  }
};

// Rows between flushes: a row is under 600 bytes, so 512 of them stay well inside the 1 MiB stdio
// buffer and stdio never writes half a row by itself. A plant killed outright (SIGKILL) leaves
// every row but at most the one being written whole (windhover-sil-report skips a cut last line)
// and loses only the rows since the last flush; SIGINT/SIGTERM close the log whole.
constexpr std::uint64_t kRowsPerFlush = 512;
std::uint64_t g_log_rows = 0;

}  // namespace

void write_plant_csv_header(std::FILE* f) {
  bool first = true;
  for_each_plant_column(PlantRow{}, [&](const char* name, auto) {
    std::fprintf(f, first ? "%s" : ",%s", name);
    first = false;
  });
  std::fputc('\n', f);
}

void write_plant_csv_row(std::FILE* f, const PlantRow& row) {
  for_each_plant_column(row, CsvRow{f});
  std::fputc('\n', f);
  if (++g_log_rows % kRowsPerFlush == 0) {
    std::fflush(f);
  }
}

std::string plant_ulog_path(const std::string& csv) {
  const std::string ext = ".csv";
  if (csv.size() > ext.size() && csv.compare(csv.size() - ext.size(), ext.size(), ext) == 0) {
    return csv.substr(0, csv.size() - ext.size()) + ".ulg";
  }
  return csv + ".ulg";
}

std::unique_ptr<PlantUlog> open_plant_ulog(const std::string& csv,
                                           const std::vector<std::pair<std::string, std::string>>& info,
                                           const PlantParamTable& params) {
  std::string error;
  std::unique_ptr<PlantUlog> log = PlantUlog::open(plant_ulog_path(csv), info, params, error);
  if (!log) std::fprintf(stderr, "windhover-plant: no ULog file: %s\n", error.c_str());
  return log;
}

void close_plant_ulog(PlantUlog* log) {
  if (log == nullptr) return;
  std::string error;
  if (!log->close(error)) std::fprintf(stderr, "windhover-plant: the ULog file is incomplete: %s\n", error.c_str());
  const hal::posix::UlogSinkCounters c = log->sink_counters();
  if (c.dropped_messages > 0) {
    std::fprintf(stderr, "windhover-plant: the ULog file lost %llu messages in %llu gaps (the disk did not keep up)\n",
                 static_cast<unsigned long long>(c.dropped_messages), static_cast<unsigned long long>(c.dropouts));
  }
}

std::unique_ptr<PlantUlog> PlantUlog::open(const std::string& path,
                                           const std::vector<std::pair<std::string, std::string>>& info,
                                           const PlantParamTable& params, std::string& error) {
  auto sink = hal::posix::UlogFileSink::open(path, kRingBytes, error);
  if (!sink) return nullptr;
  std::unique_ptr<PlantUlog> log(new PlantUlog(std::move(sink)));
  Writer& w = log->writer_;
  // The ring is empty and larger than the whole definitions section: nothing here is refused
  // unless a message is malformed, which the check below reports.
  bool ok = ulog::write_head(w, info, params);
  FieldList step;
  for_each_plant_column(PlantRow{}, step);
  log->step_topic_ = w.add_topic("windhover_plant_step", step.fields);
  FieldList rate;
  for_each_body_rate(PlantState{}, rate);
  log->rate_topic_ = w.add_topic("windhover_plant_body_rate", rate.fields);
  FieldList esc;
  for_each_esc_column(EscEmulator(control::VehicleParams<double>{}, EscEmulatorConfig{}), esc);
  log->esc_topic_ = w.add_topic("windhover_plant_esc", esc.fields);
  FieldList status;
  for_each_status_field(dronecan::EscStatus{}, status);
  log->status_topic_ = w.add_topic("windhover_plant_esc_status", status.fields);
  FieldList timing;
  for_each_timing_field(0, 0, false, timing);
  log->timing_topic_ = w.add_topic("windhover_plant_timing", timing.fields);
  const auto sensor_fields = [](auto list, const auto& none) {
    FieldList f;
    list(none, f);
    return f.fields;
  };
  log->imu_topic_ = w.add_topic(
      "windhover_plant_imu", sensor_fields([](auto& s, auto& v) { hal::for_each_imu_field(s, v); }, hal::ImuSample{}));
  log->baro_topic_ =
      w.add_topic("windhover_plant_baro",
                  sensor_fields([](auto& s, auto& v) { hal::for_each_baro_field(s, v); }, hal::BaroSample{}));
  log->mag_topic_ = w.add_topic(
      "windhover_plant_mag", sensor_fields([](auto& s, auto& v) { hal::for_each_mag_field(s, v); }, hal::MagSample{}));
  log->gnss_topic_ =
      w.add_topic("windhover_plant_gnss",
                  sensor_fields([](auto& s, auto& v) { hal::for_each_gnss_field(s, v); }, hal::GnssSample{}));
  log->ext_topic_ =
      w.add_topic("windhover_plant_ext",
                  sensor_fields([](auto& s, auto& v) { hal::for_each_ext_field(s, v); }, hal::ExtPositionSample{}));
  ok = w.begin_data() && ok;  // every format above: the specification ends the definitions here
  const bool topics = log->step_topic_ >= 0 && log->rate_topic_ >= 0 && log->esc_topic_ >= 0 &&
                      log->status_topic_ >= 0 && log->timing_topic_ >= 0 && log->imu_topic_ >= 0 &&
                      log->baro_topic_ >= 0 && log->mag_topic_ >= 0 && log->gnss_topic_ >= 0 && log->ext_topic_ >= 0;
  if (!ok || !topics) {
    error = "cannot write the definitions of " + path + " (" + std::to_string(w.counters().malformed) +
            " malformed messages, " + std::to_string(w.counters().refused_by_sink) + " refused)";
    std::string ignored;
    log->close(ignored);
    return nullptr;
  }
  return log;
}

void PlantUlog::step(std::uint64_t t_us, const PlantRow& row, const EscEmulator& escs) {
  Packer p;
  p.put(t_us);
  for_each_plant_column(row, p);
  (void)writer_.data(step_topic_, p.bytes());  // a message the ring has no room for: the sink counts it
  Packer r;
  r.put(t_us);
  for_each_body_rate(row.state, r);
  (void)writer_.data(rate_topic_, r.bytes());
  Packer e;
  e.put(t_us);
  for_each_esc_column(escs, e);
  (void)writer_.data(esc_topic_, e.bytes());
}

void PlantUlog::esc_status(std::uint64_t t_us, std::span<const dronecan::EscStatus> sent) {
  for (const dronecan::EscStatus& s : sent) {
    Packer p;
    p.put(t_us);
    for_each_status_field(s, p);
    (void)writer_.data(status_topic_, p.bytes());
  }
}

void PlantUlog::timing(std::uint64_t t_us, std::uint64_t wait_ns, std::uint64_t step_ns, bool held) {
  Packer p;
  p.put(t_us);
  for_each_timing_field(wait_ns, step_ns, held, p);
  (void)writer_.data(timing_topic_, p.bytes());
}

}  // namespace windhover::sil
