// windhover-record-stimulus: flies a scenario in the in-process closed loop (sil/sim, the plant
// against the firmware's control::Cascade in float) and records every control step's inputs and
// the host build's outputs to a stimulus file (stimulus_format.hpp) that the Cortex-M7 image
// replays in qemu (boards/mps2-an500) and the host replays in tests/boards (replay_test.cpp).
//
//   windhover-record-stimulus --out stimulus.bin [--scenario figure8] [--airframe iris]
//                             [--duration 6] [--rate 1000]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "sil/config/airframe.hpp"
#include "sil/sim/closed_loop.hpp"
#include "sil/sim/flight_controller.hpp"
#include "sil/sim/gain_file.hpp"
#include "sil/sim/scenario.hpp"
#include "tests/boards/equivalence/loop_replay.hpp"
#include "tests/boards/equivalence/stimulus_format.hpp"

namespace {

using windhover::boards::equivalence::FloatCursor;
namespace eq = windhover::boards::equivalence;
namespace control = windhover::control;
namespace sil = windhover::sil;

// The paper's cascade, recording what it is given and what it answers.
class RecordingController final : public sil::FlightController {
 public:
  RecordingController(const control::VehicleParams<float>& nominal, const control::ControllerConfig& config,
                      float rate_hz, std::vector<float>* records)
      : inner_(nominal, config, rate_hz), records_(records) {}
  void reset() override { inner_.reset(); }
  const control::CascadeOutput& step(const control::VehicleState& state, const control::Setpoint& sp) override {
    const control::CascadeOutput& out = inner_.step(state, sp);
    const std::size_t at = records_->size();
    records_->resize(at + eq::kRecordFloats);
    FloatCursor cursor(std::span<float>(records_->data() + at, eq::kRecordFloats));
    eq::encode_inputs(eq::StepInputs{state, sp}, cursor);
    eq::encode_outputs(eq::output_values(out), cursor);
    return out;
  }
  [[nodiscard]] const control::CascadeStatus& status() const override { return inner_.status(); }

 private:
  sil::CascadeController inner_;
  std::vector<float>* records_;
};

struct Options {
  std::string out;
  std::string scenario{"figure8"};
  std::string airframe{"iris"};
  double duration_s{6.0};
  double rate_hz{1000.0};
};

[[noreturn]] void usage(const char* problem) {
  std::fprintf(stderr,
               "windhover-record-stimulus: %s\n"
               "usage: windhover-record-stimulus --out FILE [--scenario NAME] [--airframe NAME] [--duration S] "
               "[--rate HZ]\n",
               problem);
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) {
      usage(("missing value after " + arg).c_str());
    }
    const std::string value = argv[++i];
    if (arg == "--out") {
      o.out = value;
    } else if (arg == "--scenario") {
      o.scenario = value;
    } else if (arg == "--airframe") {
      o.airframe = value;
    } else if (arg == "--duration") {
      o.duration_s = std::stod(value);
    } else if (arg == "--rate") {
      o.rate_hz = std::stod(value);
    } else {
      usage(("unknown option " + arg).c_str());
    }
  }
  if (o.out.empty()) {
    usage("--out is required");
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options opt = parse(argc, argv);
  sil::RunConfig cfg;
  cfg.scenario = sil::find_scenario(opt.scenario);
  cfg.airframe_name = opt.airframe;
  cfg.airframe = sil::load_airframe_by_name(opt.airframe).params;
  cfg.gains_name = cfg.scenario.default_gains.empty() ? opt.airframe : cfg.scenario.default_gains;
  cfg.gains = sil::load_gains(sil::find_gains(cfg.gains_name)).config;
  cfg.rate_hz = opt.rate_hz;
  cfg.duration_s = opt.duration_s;
  cfg.log_rate_hz = 0.0;

  std::vector<float> records;
  const control::VehicleParams<float> nominal = cfg.airframe.cast<float>();
  cfg.make_controller = [&](const control::VehicleParams<float>& model, float rate) {
    return std::make_unique<RecordingController>(model, cfg.gains, rate, &records);
  };
  const sil::Summary summary = sil::run_closed_loop(cfg, nullptr);
  if (summary.diverged) {
    std::fprintf(stderr, "windhover-record-stimulus: the run diverged (%s)\n", summary.diverged_reason.c_str());
    return 1;
  }

  // Second pass: the host's flight loop over the same states; its commands join each record.
  static eq::LoopReplay loop;  // static: the flight loop is large
  const control::ConfigIssue issue =
      loop.configure(nominal, cfg.gains, static_cast<float>(opt.rate_hz), cfg.scenario.mission);
  if (!issue.ok()) {
    std::fprintf(stderr, "windhover-record-stimulus: flight loop configuration rejected: %s\n", issue.key);
    return 1;
  }
  for (std::size_t at = 0; at < records.size(); at += eq::kRecordFloats) {
    FloatCursor record(std::span<float>(records.data() + at, eq::kRecordFloats));
    eq::StepInputs in;
    eq::OutputValues outputs{};
    eq::decode_inputs(record, in);
    eq::decode_outputs(record, outputs);
    eq::set_loop_outputs(loop.step(in.state), outputs);
    FloatCursor rewrite(std::span<float>(records.data() + at + eq::kInputFloats, eq::kOutputFloats));
    eq::encode_outputs(outputs, rewrite);
  }

  std::vector<float> config(eq::vehicle_field_count() + eq::controller_field_count());
  FloatCursor cursor(config);
  eq::encode_vehicle(nominal, cursor);
  eq::encode_controller(cfg.gains, cursor);
  eq::StimulusHeader header;
  header.record_count = static_cast<std::uint32_t>(records.size() / eq::kRecordFloats);
  header.vehicle_field_count = static_cast<std::uint32_t>(eq::vehicle_field_count());
  header.controller_field_count = static_cast<std::uint32_t>(eq::controller_field_count());
  header.rate_hz = static_cast<float>(opt.rate_hz);
  header.mission = static_cast<std::uint32_t>(cfg.scenario.mission);

  std::FILE* out = std::fopen(opt.out.c_str(), "wb");
  if (out == nullptr) {
    std::fprintf(stderr, "windhover-record-stimulus: cannot write %s: %s\n", opt.out.c_str(), std::strerror(errno));
    return 1;
  }
  const bool ok = std::fwrite(&header, sizeof header, 1, out) == 1 &&
                  std::fwrite(config.data(), sizeof(float), config.size(), out) == config.size() &&
                  std::fwrite(records.data(), sizeof(float), records.size(), out) == records.size();
  if (std::fclose(out) != 0 || !ok) {
    std::fprintf(stderr, "windhover-record-stimulus: writing %s failed\n", opt.out.c_str());
    return 1;
  }
  std::printf("%s: %u steps of %s on %s at %.0f Hz (%zu bytes)\n", opt.out.c_str(), header.record_count,
              opt.scenario.c_str(), opt.airframe.c_str(), opt.rate_hz,
              sizeof header + (config.size() + records.size()) * sizeof(float));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "windhover-record-stimulus: %s\n", e.what());
  return 1;
}
