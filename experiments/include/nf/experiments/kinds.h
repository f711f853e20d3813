// The experiment kinds' entry points, one per `kind:` of a config (table in experiment_kinds.cc).
// Each reads its own keys from `config` strictly (the runner calls Finish() afterwards), writes its data
// files through context->Output(name) and fills context->metrics. A kind that needs another run's output
// runs that config in-process with RunNestedExperiment (nf/experiments/run.h).
//
// Each kind owner may add declarations here for the kinds of its file.
#ifndef NF_EXPERIMENTS_KINDS_H_
#define NF_EXPERIMENTS_KINDS_H_

#include "nf/core/yaml_reader.h"
#include "nf/experiments/experiment_kind.h"

namespace nf {

// experiments/src/kinds/control_kinds.cc (control engineer).
void RunPumpSweep(YamlReader* config, RunContext* context);             // kind: pump_sweep
void RunOpenLoop(YamlReader* config, RunContext* context);              // kind: open_loop
void RunClosedLoopExperiment(YamlReader* config, RunContext* context);  // kind: closed_loop
void RunAcquisition(YamlReader* config, RunContext* context);           // kind: acquisition

// experiments/src/kinds/identification_kinds.cc (identification engineer).
void RunIdentification(YamlReader* config, RunContext* context);  // kind: identification

// experiments/src/kinds/learning_control_kinds.cc (learning-control engineer).
void RunLearningControl(YamlReader* config, RunContext* context);  // kind: learning_control

}  // namespace nf

#endif  // NF_EXPERIMENTS_KINDS_H_
