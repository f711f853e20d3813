#include "nf/control/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "config_util.h"
#include "nf/control/analysis.h"
#include "nf/control/electro_hydraulic_plant.h"
#include "nf/control/open_loop_controller.h"
#include "nf/core/check.h"

namespace nf {
namespace {

void ReadElectroHydraulic(YamlReader* r, ElectroHydraulicParams* p) { ReadOptionFields(r, p); }

void ReadSimple(YamlReader* r, SimplePlantParams* p) { ReadOptionFields(r, p); }

bool IsMultiple(double period, double step) {
  const double n = std::round(period / step);
  return n >= 1.0 && std::abs(n * step - period) <= 1e-9 * period;
}
}  // namespace

PlantConfig ReadPlantConfig(YamlReader* reader) {
  PlantConfig c;
  reader->ReadChoice("model", {"electro_hydraulic", "simple"}, &c.model);
  if (c.model == "simple") {
    ReadSimple(reader, &c.simple);
  } else {
    ReadElectroHydraulic(reader, &c.electro_hydraulic);
  }
  return c;
}

SensorConfig ReadSensorConfig(YamlReader* reader) {
  SensorConfig c;
  reader->ReadChoice("velocity_mode", {"derivative", "measured"}, &c.velocity_mode);
  ReadOptionFields(reader, &c);
  return c;
}

ControllerConfig ReadControllerConfig(YamlReader* reader) {
  ControllerConfig c;
  reader->ReadChoice("type", {"open_loop", "proportional"}, &c.type);
  if (c.type == "proportional") {
    ReadOptionFields(reader, &c.proportional);
  } else {
    reader->Read("saturation_rpm", &c.open_loop_saturation_rpm);
    if (!(c.open_loop_saturation_rpm > 0.0)) reader->Fail("saturation_rpm", "expected > 0");
    if (!reader->Has("profile"))
      reader->Fail("profile", "expected a motor-speed profile (a reference map in rpm)");
    YamlReader profile = reader->Child("profile");
    c.profile = ReadReferenceConfig(&profile);
  }
  return c;
}

std::uint64_t ReferenceSeed(std::uint64_t run_seed) { return control_internal::Mix(run_seed, 0x5245465FULL); }
std::uint64_t SensorSeed(std::uint64_t run_seed) { return control_internal::Mix(run_seed, 0x53454E53ULL); }

ClosedLoopConfig ReadClosedLoopConfig(YamlReader* reader, std::uint64_t seed) {
  ClosedLoopConfig c;
  reader->Read("duration", &c.duration);
  if (!(c.duration > 0.0)) reader->Fail("duration", "expected > 0 s");
  reader->Read("sampling_period", &c.sampling_period);
  if (!(c.sampling_period > 0.0)) reader->Fail("sampling_period", "expected > 0 s");
  YamlReader plant = reader->Child("plant");
  c.plant = ReadPlantConfig(&plant);
  if (!IsMultiple(c.sampling_period, c.plant.integration_step())) {
    std::ostringstream msg;
    msg << "expected a positive multiple of the plant's integration step " << c.plant.integration_step()
        << " s";
    reader->Fail("sampling_period", msg.str());
  }
  YamlReader sensors = reader->Child("sensors");
  c.sensors = ReadSensorConfig(&sensors);
  YamlReader reference = reader->Child("reference");
  c.reference = ReadReferenceConfig(&reference);
  const Reference built(c.reference, ReferenceSeed(seed));
  std::ostringstream what;
  what << "the stroke";
  CheckReferenceInside(
      built, 0.0, c.plant.stroke(), c.duration, c.sampling_period, what.str() + " [m]", &reference);
  return c;
}

std::unique_ptr<Plant> MakePlant(const PlantConfig& config) {
  if (config.model == "simple") return std::make_unique<SimplePlant>(config.simple);
  NF_THROW_UNLESS(config.model == "electro_hydraulic",
                  "MakePlant(): model = '" << config.model << "', expected 'electro_hydraulic' or 'simple'");
  return std::make_unique<ElectroHydraulicPlant>(config.electro_hydraulic);
}

std::unique_ptr<Controller> MakeController(const ControllerConfig& config, std::uint64_t seed) {
  if (config.type == "open_loop") {
    return std::make_unique<OpenLoopController>(Reference(config.profile, ReferenceSeed(seed)),
                                                config.open_loop_saturation_rpm);
  }
  NF_THROW_UNLESS(config.type == "proportional",
                  "MakeController(): type = '" << config.type << "', expected 'proportional' or 'open_loop'");
  return std::make_unique<ProportionalController>(config.proportional);
}

Trace RunClosedLoop(const Plant& plant, Sensors* sensors, const Reference& reference, Controller* controller,
                    double duration, double sampling_period, Eigen::VectorXd* state) {
  Trace trace;
  RunClosedLoopInto(plant, sensors, reference, controller, duration, sampling_period, state, &trace);
  return trace;
}

namespace {
// The sample loop of RunClosedLoopInto (trace sized and y_ref filled): sized once, then written through
// raw pointers, so there are no per-sample capacity checks and the compiler keeps the column pointers in
// registers (push_back reloads each vector's end through memory).
template <typename PlantT, typename ControllerT>
void RunSamples(const PlantT& plant, Sensors* sensors, ControllerT* controller, long n, double sampling_period,
                Eigen::VectorXd* state, Trace* trace) {
  double* const t_col = trace->t.data();
  const double* const y_ref_col = trace->y_ref.data();
  double* const y_col = trace->y.data();
  double* const v_col = trace->v.data();
  double* const omega_ref_col = trace->omega_ref.data();
  double* const omega_col = trace->omega.data();
  double* const omega_p_col = trace->omega_p.data();
  double* const omega_comp_col = trace->omega_comp.data();
  double* const p_load_col = trace->p_load.data();
  double* const y_sensor_col = trace->y_sensor.data();
  double* const v_sensor_col = trace->v_sensor.data();
  double* const omega_sensor_col = trace->omega_sensor.data();
  for (long k = 0; k < n; ++k) {
    const double t = k * sampling_period;
    const PlantOutputs truth = plant.Outputs(*state);
    const SensorReading seen = sensors->Measure(truth);
    ControllerInput in;
    in.t = t;
    in.y_ref = y_ref_col[k];
    in.y = seen.y;
    in.v = seen.v;
    in.omega = seen.omega;
    const ControllerOutput out = controller->Step(in);
    t_col[k] = t;
    y_col[k] = truth.y;
    v_col[k] = truth.v;
    omega_ref_col[k] = out.omega_ref;
    omega_col[k] = truth.omega;
    omega_p_col[k] = out.omega_p;
    omega_comp_col[k] = out.omega_comp;
    p_load_col[k] = truth.p_load;
    y_sensor_col[k] = seen.y;
    v_sensor_col[k] = seen.v;
    omega_sensor_col[k] = seen.omega;
    plant.Advance(out.omega_ref, sampling_period, state);
  }
}
}  // namespace

void RunClosedLoopInto(const Plant& plant, Sensors* sensors, const Reference& reference,
                       Controller* controller, double duration, double sampling_period,
                       Eigen::VectorXd* state, Trace* trace_out) {
  NF_DEMAND(sensors != nullptr && controller != nullptr && state != nullptr && trace_out != nullptr);
  NF_THROW_UNLESS(sampling_period > 0.0 && IsMultiple(sampling_period, plant.integration_step()),
                  "RunClosedLoop(): sampling_period = " << sampling_period
                                                        << " s, expected a positive multiple of the plant's "
                                                           "integration step "
                                                        << plant.integration_step() << " s");
  NF_THROW_UNLESS(duration > 0.0, "RunClosedLoop(): duration = " << duration << " s, expected > 0");
  const long n = std::lround(duration / sampling_period);
  Trace& trace = *trace_out;
  trace.ResizeForOverwrite(static_cast<int>(n));
  // The reference does not depend on the loop: all of it first (Reference::Sample, vectorised sines).
  reference.Sample(sampling_period, n, trace.y_ref.data());
  // The commonest fast pairing runs without virtual calls (SimplePlant and ProportionalController are
  // final and inline): the loop is one chain of dependent steps, measure -> control -> plant.
  const auto* simple = dynamic_cast<const SimplePlant*>(&plant);
  auto* proportional = dynamic_cast<ProportionalController*>(controller);
  if (simple != nullptr && proportional != nullptr) {
    RunSamples(*simple, sensors, proportional, n, sampling_period, state, &trace);
  } else {
    RunSamples(plant, sensors, controller, n, sampling_period, state, &trace);
  }
}

Trace RunClosedLoop(const ClosedLoopConfig& config, Controller* controller,
                    const ClosedLoopOptions& options) {
  Trace trace;
  RunClosedLoopInto(config, controller, options, &trace);
  return trace;
}

void RunClosedLoopInto(const ClosedLoopConfig& config, Controller* controller,
                       const ClosedLoopOptions& options, Trace* trace) {
  NF_DEMAND(controller != nullptr && trace != nullptr);
  const std::unique_ptr<Plant> plant = MakePlant(config.plant);
  Sensors sensors(config.sensors, config.sampling_period, SensorSeed(options.seed));
  const Reference reference(config.reference, ReferenceSeed(options.seed));
  Eigen::VectorXd state = plant->InitialState();
  if (options.initial_state != nullptr) {
    NF_THROW_UNLESS(options.initial_state->size() == state.size(),
                    "RunClosedLoop(): initial state has " << options.initial_state->size()
                                                          << " entries, expected " << state.size()
                                                          << " for plant " << plant->name());
    state = *options.initial_state;
  }
  controller->Reset();
  RunClosedLoopInto(
      *plant, &sensors, reference, controller, config.duration, config.sampling_period, &state, trace);
  if (options.final_state != nullptr) *options.final_state = state;
}

Trace RunClosedLoop(const ClosedLoopConfig& config, Controller* controller, std::uint64_t seed) {
  ClosedLoopOptions options;
  options.seed = seed;
  return RunClosedLoop(config, controller, options);
}

FrequencyResponseOptions ReadFrequencyResponseOptions(YamlReader* reader) {
  FrequencyResponseOptions o;
  ReadOptionFields(reader, &o);
  return o;
}

FrequencyResponse MeasureFrequencyResponse(const ClosedLoopConfig& loop, const ControllerConfig& controller,
                                           const FrequencyResponseOptions& options, std::uint64_t seed) {
  std::string error;
  NF_THROW_UNLESS(options.IsValid(&error), "MeasureFrequencyResponse(): " << error);
  const double stroke = loop.plant.stroke();
  NF_THROW_UNLESS(options.offset - options.amplitude >= 0.0 && options.offset + options.amplitude <= stroke,
                  "MeasureFrequencyResponse(): the sine " << options.offset << " ± " << options.amplitude
                                                          << " m leaves the stroke [0, " << stroke << "] m");
  FrequencyResponse response;
  const std::unique_ptr<Controller> c = MakeController(controller, seed);
  for (double f : options.frequencies) {
    ClosedLoopConfig run = loop;
    run.reference = ReferenceConfig{};
    run.reference.type = "sine";
    run.reference.offset = options.offset;
    run.reference.amplitude = options.amplitude;
    run.reference.frequency = f;
    run.duration = options.settle + options.periods / f;
    const Trace trace = RunClosedLoop(run, c.get(), seed);
    response.frequencies.push_back(f);
    response.ratios.push_back(AmplitudeRatio(trace.t, trace.y_ref, trace.y, f, options.settle));
  }
  // Below this the piston hardly leaves the dead zone at the lowest frequency and the normalisation (hence
  // the bandwidth) would be meaningless.
  constexpr double kMinLowFrequencyRatio = 0.2;
  NF_THROW_UNLESS(response.ratios[0] >= kMinLowFrequencyRatio,
                  "MeasureFrequencyResponse(): amplitude ratio "
                      << response.ratios[0] << " at " << options.frequencies[0] << " Hz, expected >= "
                      << kMinLowFrequencyRatio << ": with amplitude = " << options.amplitude
                      << " m the piston hardly leaves the dead zone; use a larger amplitude");
  response.bandwidth_hz = BandwidthFromResponse(response.frequencies, response.ratios);
  return response;
}

}  // namespace nf
