// TEMPORARY: subcommands whose owner's file does not exist yet, so that `nfdrive` links meanwhile.
// Each one is deleted as soon as its owner's cmd_*.cc appears.
#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>

#include "nf/experiments/commands.h"

namespace nf {
namespace {
void NotYet(CLI::App* app, const char* name) {
  auto* cmd = app->add_subcommand(name, "(not implemented yet)");
  cmd->allow_extras();
  cmd->callback([name] {
    std::cerr << "nfdrive " << name << ": not implemented yet\n";
    std::exit(1);
  });
}
}  // namespace

void AddEvalCommand(CLI::App* app) { NotYet(app, "eval"); }      // cmd_eval.cc
void AddExportCommand(CLI::App* app) { NotYet(app, "export"); }  // cmd_model.cc
void AddImportCommand(CLI::App* app) { NotYet(app, "import"); }  // cmd_model.cc
void AddFitCommand(CLI::App* app) { NotYet(app, "fit"); }        // cmd_fit.cc
void AddLearnersCommand(CLI::App* app) { NotYet(app, "learners"); }  // cmd_fit.cc

}  // namespace nf
