// nfdrive export / nfdrive import: model files to and from fuzzylite FLL and MATLAB FIS
// (core/include/nf/core/io/fll_format.h, fis_format.h); export also to C (nf/core/io/c_export.h).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "nf/core/check.h"
#include "nf/core/io/c_export.h"
#include "nf/core/io/fis_format.h"
#include "nf/core/io/fll_format.h"
#include "nf/core/io/model_io.h"
#include "nf/core/io/model_kinds.h"
#include "nf/experiments/commands.h"
#include "nf/experiments/output_guard.h"

namespace nf {
namespace {

// "fll" or "fis": `format` if given, else from the extension of `path` (`what` names the option).
std::string ResolveFormat(const std::string& format, const std::string& path, const std::string& what) {
  if (!format.empty()) {
    if (format == "c" && what == "--out") return format;
    NF_THROW_UNLESS(format == "fll" || format == "fis",
                    "--format: found '" << format << "', expected "
                                        << (what == "--out" ? "fll, fis or c" : "fll or fis"));
    return format;
  }
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".fll" || ext == ".FLL") return "fll";
  if (ext == ".fis" || ext == ".FIS") return "fis";
  throw InputError(what + " " + path + ": cannot tell the format from the extension '" + ext +
                   "', expected .fll or .fis, or give --format fll|fis");
}

std::string Describe(const TunableModel& model) { return KindOf(model).describe(model); }

}  // namespace

void AddExportCommand(CLI::App* app) {
  auto* cmd = app->add_subcommand("export",
                                  "Write a model (JSON) as a fuzzylite FLL or MATLAB FIS file (Takagi-Sugeno, "
                                  "constant or linear outputs, wtaver), or as C source (any model kind).");
  struct Args {
    std::string model, format, out, c_type = "double";
    CExportOptions c;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("--model", args->model, "Model file to export (nfdrive JSON, see core/README.md)")
      ->required();
  cmd->add_option(
      "--format",
      args->format,
      "fll (fuzzylite Language), fis (MATLAB) or c (C99 header and source for a controller, into the "
      "folder --out); default: from --out's extension");
  cmd->add_option(
         "--out",
         args->out,
         "File to write, or for --format c the folder of <prefix>.h and <prefix>.c (written atomically)")
      ->required();
  cmd->add_option("--c-type", args->c_type, "--format c: double or float");
  cmd->add_option("--prefix", args->c.prefix, "--format c: prefix of every symbol and of the file names");
  cmd->add_flag("--with-update",
                args->c.with_update,
                "--format c, grid models: also the online update of the conclusions (eq. 35 / 37) and the "
                "control step");
  cmd->callback([args] {
    const std::string format = ResolveFormat(args->format, args->out, "--out");
    if (format == "c") {
      NF_THROW_UNLESS(FromString(args->c_type, &args->c.c_type),
                      "--c-type: found '" << args->c_type << "', expected double or float");
      const std::filesystem::path dir(args->out);
      RefuseOutputOverInput("--out", (dir / (args->c.prefix + ".h")).string(), {{"--model", args->model}});
      RefuseOutputOverInput("--out", (dir / (args->c.prefix + ".c")).string(), {{"--model", args->model}});
      const std::unique_ptr<TunableModel> model = LoadAnyModel(args->model);
      const auto [header, source] = ExportC(*model, args->c, args->out, args->model);
      std::cout << "nfdrive export: " << args->model << " (" << Describe(*model) << ") -> " << header << ", "
                << source << " (C99, " << args->c_type << (args->c.with_update ? ", with the update" : "")
                << ")\n";
      return;
    }
    NF_THROW_UNLESS(
        args->c_type == "double" && args->c.prefix == CExportOptions().prefix && !args->c.with_update,
        "--c-type, --prefix and --with-update apply to --format c only, found --format " << format);
    RefuseOutputOverInput("--out", args->out, {{"--model", args->model}});
    const std::unique_ptr<TunableModel> model = LoadAnyModel(args->model);
    if (format == "fll") {
      ExportAnyFll(*model, args->out);
    } else {
      ExportAnyFis(*model, args->out);
    }
    std::cout << "nfdrive export: " << args->model << " (" << Describe(*model) << ") -> " << args->out << " ("
              << format << ")\n";
  });
}

void AddImportCommand(CLI::App* app) {
  auto* cmd = app->add_subcommand("import",
                                  "Read a fuzzylite FLL or MATLAB FIS Takagi-Sugeno model (zero or first "
                                  "order, grid or any rules) into a model file (JSON) of the simplest kind.");
  struct Args {
    std::string in, format, out;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("in,--in", args->in, "FLL or FIS file to import (positional or --in)")->required();
  cmd->add_option("--format", args->format, "fll or fis; default: from the input's extension");
  cmd->add_option("--out", args->out, "Model file to write (nfdrive JSON; written atomically)")->required();
  cmd->callback([args] {
    const std::string format = ResolveFormat(args->format, args->in, "--in");
    RefuseOutputOverInput("--out", args->out, {{"--in", args->in}});
    const std::unique_ptr<TunableModel> model =
        format == "fll" ? ImportAnyFll(args->in) : ImportAnyFis(args->in);
    const nlohmann::json extra = {{"metadata", {{"imported_from", args->in}, {"imported_format", format}}}};
    SaveAnyModel(*model, args->out, extra);
    std::cout << "nfdrive import: " << args->in << " (" << Describe(*model) << ") -> " << args->out << "\n";
  });
}

}  // namespace nf
