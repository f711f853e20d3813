// The `nfdrive` command line: one Add*Command per subcommand, each in experiments/src/cmd_*.cc.
// A command reports bad input by throwing nf::InputError; main() prints "nfdrive: error: <what>" to
// stderr and exits with status 2 (1 for other failures).
#ifndef NF_EXPERIMENTS_COMMANDS_H_
#define NF_EXPERIMENTS_COMMANDS_H_

#include <CLI/CLI.hpp>

namespace nf {

void AddEvalCommand(CLI::App* app);       // nfdrive eval      (cmd_eval.cc)
void AddExportCommand(CLI::App* app);     // nfdrive export    (cmd_model.cc)
void AddImportCommand(CLI::App* app);     // nfdrive import    (cmd_model.cc)
void AddFitCommand(CLI::App* app);        // nfdrive fit       (cmd_fit.cc)
void AddLearnersCommand(CLI::App* app);   // nfdrive learners  (cmd_fit.cc)
void AddRunCommand(CLI::App* app);        // nfdrive run       (cmd_run.cc)
void AddReproduceCommand(CLI::App* app);  // nfdrive reproduce (cmd_reproduce.cc)
void AddCompareCommand(CLI::App* app);    // nfdrive compare   (cmd_compare.cc)

}  // namespace nf

#endif  // NF_EXPERIMENTS_COMMANDS_H_
