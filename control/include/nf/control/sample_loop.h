// The sample loop of the closed-loop harness (RunClosedLoopInto), compiled per plant type.
//
// A plant's table entry (plant_registry.h) hands the harness SampleLoopFor<ItsPlant>: the loop then
// calls the plant's Advance and Outputs directly (inlined where the plant defines them in its header)
// instead of through the Plant interface, and a ProportionalController directly too. The harness itself
// names no plant type. SampleLoopFor<Plant> is the loop over the virtual interface.
//
// Per sample k (t_k = k T): the sensors measure the true outputs, the controller steps on what they saw,
// the trace records the truth, the sensors and the command, and the plant advances over T with the
// command held. The trace must be sized to n rows with y_ref already filled.
#ifndef NF_CONTROL_SAMPLE_LOOP_H_
#define NF_CONTROL_SAMPLE_LOOP_H_

#include <Eigen/Core>

#include "nf/control/controller.h"
#include "nf/control/plant.h"
#include "nf/control/proportional_controller.h"
#include "nf/control/sensors.h"
#include "nf/control/trace.h"

namespace nf {

// Runs n samples of period `sampling_period` from *state (updated in place) into *trace. `plant` must be
// a PlantT.
using SampleLoop = void (*)(const Plant& plant, Sensors* sensors, Controller* controller, long n,
                            double sampling_period, Eigen::VectorXd* state, Trace* trace);

namespace control_internal {

// Written through raw column pointers into storage sized once: no per-sample capacity checks, and the
// column pointers stay in registers.
template <typename PlantT, typename ControllerT>
void RunSamples(const PlantT& plant, Sensors* sensors, ControllerT* controller, long n,
                double sampling_period, Eigen::VectorXd* state, Trace* trace) {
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

}  // namespace control_internal

template <typename PlantT>
void SampleLoopFor(const Plant& plant, Sensors* sensors, Controller* controller, long n,
                   double sampling_period, Eigen::VectorXd* state, Trace* trace) {
  const PlantT& typed = static_cast<const PlantT&>(plant);
  if (auto* proportional = dynamic_cast<ProportionalController*>(controller)) {
    control_internal::RunSamples(typed, sensors, proportional, n, sampling_period, state, trace);
  } else {
    control_internal::RunSamples(typed, sensors, controller, n, sampling_period, state, trace);
  }
}

}  // namespace nf

#endif  // NF_CONTROL_SAMPLE_LOOP_H_
