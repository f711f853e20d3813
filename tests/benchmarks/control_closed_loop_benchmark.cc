// Closed-loop simulation speed: simulated seconds per wall second (counter `realtime_factor`) for the
// P-controlled loop with the physical plant (target >= 1000x real time) and the simple plant (target
// >= 20,000x), same reference, sensors and 1 ms sampling. There is no fuzzylite peer for a plant
// simulation; the peer here is the simple plant, and the summary line prints the ratio of the two.
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "nf/control/closed_loop.h"
#include "nf/control/electro_hydraulic_plant.h"
#include "nf/control/simple_plant.h"

namespace {

std::map<std::string, double>& Factors() {
  static std::map<std::string, double> factors;
  return factors;
}

nf::ClosedLoopConfig LoopConfig(const std::string& model, double duration) {
  nf::ClosedLoopConfig c;
  c.plant.model = model;
  c.duration = duration;
  c.reference.type = "sine";
  c.reference.offset = 0.1;
  c.reference.amplitude = 0.08;
  c.reference.frequency = 0.25;
  return c;
}

void RunLoop(benchmark::State& state, const std::string& model) {
  const double duration = 10.0;  // simulated seconds per iteration
  const nf::ClosedLoopConfig config = LoopConfig(model, duration);
  nf::ProportionalController controller{nf::ProportionalControllerConfig{}};
  double simulated = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {
    nf::Trace trace = nf::RunClosedLoop(config, &controller, 1);
    benchmark::DoNotOptimize(trace.y.back());
    simulated += duration;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  state.counters["simulated_s"] = simulated;
  state.counters["realtime_factor"] = simulated / wall;
  Factors()[model] = simulated / wall;
}

void BM_ClosedLoopElectroHydraulic(benchmark::State& state) { RunLoop(state, "electro_hydraulic"); }
void BM_ClosedLoopSimple(benchmark::State& state) { RunLoop(state, "simple"); }

// The plant alone (no sensors, controller or trace): the integrator's share of the loop.
void BM_ElectroHydraulicPlantAdvance(benchmark::State& state) {
  const nf::ElectroHydraulicPlant plant{nf::ElectroHydraulicParams{}};
  Eigen::VectorXd x = plant.InitialState();
  int k = 0;
  for (auto _ : state) {
    plant.Advance((k++ / 500) % 2 == 0 ? 2000.0 : -2000.0, 1e-3, &x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["realtime_factor"] = benchmark::Counter(1e-3 * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_ClosedLoopElectroHydraulic)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ClosedLoopSimple)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_ElectroHydraulicPlantAdvance)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  const auto& f = Factors();
  if (f.count("electro_hydraulic") && f.count("simple")) {
    const double eh = f.at("electro_hydraulic"), simple = f.at("simple");
    std::printf("closed loop, simulated s per wall s: electro_hydraulic %.0fx (target >= 1000x: %s), simple %.0fx "
                "(target >= 20000x: %s); simple/physical = %.1f\n",
                eh, eh >= 1000.0 ? "met" : "MISSED", simple, simple >= 20000.0 ? "met" : "MISSED", simple / eh);
  }
  return 0;
}
