// fowtccd: control co-design of floating offshore wind turbines.
//   fowtccd <command> [--flags]     (fowtccd help for the list)
//   fowtccd --version
#include <algorithm>
#include <cstring>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "apps/common/version.h"
#include "apps/fowtccd/cli_common.h"
#include "apps/fowtccd/commands.h"
#include "core/util/error.h"
#include "core/util/paths.h"

namespace {

// A command: what it answers (its line in the overview), its entry, the
// flags it takes (gflags names; any other flag set on the command line is
// an error) and its usage text (synopsis and what it does; --help appends
// the flags).
struct Command {
  const char* name;
  const char* answers;
  int (*run)();
  std::vector<std::string> flags;
  const char* usage;
};

// In the order a new user runs them (fowtccd help lists them so).
const Command kCommands[] = {
    {"trim",
     "one design's operating points, periods and static stability",
     fowtccd::cli::RunTrim,
     {"config", "cs", "cd", "out"},
     "fowtccd trim [--config=F] [--cs=M --cd=M] --out=DIR\n"
     "  Trims the reduced-order model at the config's linearization winds\n"
     "  (default 3..25 m/s) for one plant design (default: nominal).\n"
     "  Writes operating_points.csv and summary.json (rated power and wind,\n"
     "  platform-pitch period and tower frequency from the eigenvalues of A,\n"
     "  static stability). A statically unstable design writes summary.json\n"
     "  only, with statically_stable=false and the reason.\n"},
    {"linearize",
     "the linear models of every design of the grid at every wind",
     fowtccd::cli::RunLinearize,
     {"config", "threads", "out"},
     "fowtccd linearize [--config=F] [--threads=N] --out=DIR\n"
     "  Trims and linearizes every plant design of the config's grid at\n"
     "  every linearization wind, in parallel. Writes linear_models.json\n"
     "  (docs/database-format.md) and summary.json (n_models, n_unstable,\n"
     "  the unstable designs by name, elapsed_s).\n"},
    {"validate-lpv",
     "how well the LPV model fits its linear models (checks P1-P6)",
     fowtccd::cli::RunValidateLpv,
     {"source", "config", "extrapolation", "reduction", "torque_feedback", "out"},
     "fowtccd validate-lpv [--source=rom|lin:DIR|mat:FILE] [--config=F]\n"
     "    [--extrapolation=linear|pchip|clamp|error] [--reduction=truncate|residualize]\n"
     "    [--torque-feedback=remove|keep] --out=DIR\n"
     "  The paper's LPV checks P1-P6 on one design's linear models: structure,\n"
     "  sparsity, stationarity, alternate-point prediction, H-infinity error of\n"
     "  (gen speed, platform pitch) x (torque, blade pitch) at left-out winds,\n"
     "  and for rom the time-domain comparison (nonlinear vs LPV vs LTI) and\n"
     "  the plant-direction check at 12 m/s. lin/mat models are opened first:\n"
     "  the generator-torque feedback ServoDyn's law left in A is removed\n"
     "  (--torque-feedback=keep: read as they are). Writes hinf.csv,\n"
     "  transfer_functions.csv, alternate_points.csv, time_domain.csv and\n"
     "  plant_hinf.csv (rom),\n"
     "  torque_feedback.csv (lin/mat, the gain removed per wind), summary.json.\n"},
    {"lpv-eval",
     "the LPV model (A, B, C, D, operating point) at one wind",
     fowtccd::cli::RunLpvEval,
     {"source", "config", "wind", "cs", "cd", "plant_interp", "extrapolation", "reduction",
      "torque_feedback", "out"},
     "fowtccd lpv-eval [--source=rom|lin:DIR|mat:FILE] [--config=F] --wind=W\n"
     "    [--cs=M --cd=M [--plant-interp=linear|cubic]]\n"
     "    [--extrapolation=linear|pchip|clamp|error] [--reduction=truncate|residualize]\n"
     "    [--torque-feedback=remove|keep] --out=DIR\n"
     "  The interpolated A, B, C, D, operating points and d xop/dw at wind W\n"
     "  (and, for rom, at a plant design interpolated over the plant grid),\n"
     "  as lpv_model.json, with the torque-feedback gain removed per training\n"
     "  wind (lin/mat).\n"},
    {"wind",
     "the turbulent rotor-effective wind of one wind case (DLC 1.1)",
     fowtccd::cli::RunWind,
     {"config", "case", "out"},
     "fowtccd wind [--config=F] --case=N --out=DIR\n"
     "  The rotor-effective turbulent wind of DLC 1.1 case N (1..11: mean 4, 6,\n"
     "  ..., 24 m/s; IEC class I/B NTM, Kaimal spectrum, rotor-disk averaging,\n"
     "  one fixed seed per case). Writes wind.csv (t_s, wind_mps) and\n"
     "  summary.json.\n"},
    {"solve",
     "one design's power-optimal control in one wind case (Problem OC)",
     fowtccd::cli::RunSolve,
     {"config", "source", "case", "wind_file", "theta_max_deg", "omega_max_radps", "cs", "cd",
      "solver", "nodes", "output_constraints", "trace", "extrapolation", "plant_interp",
      "reduction", "torque_feedback", "out"},
     "fowtccd solve [--config=F] [--source=rom|lin:DIR|mat:FILE] (--case=N | --wind-file=F)\n"
     "    [--theta-max-deg=X] [--omega-max-radps=Y] [--cs=M --cd=M [--plant-interp=...]]\n"
     "    [--solver=ceres|ipopt [--trace]] [--nodes=N] [--extrapolation=...]\n"
     "    [--reduction=...] [--torque-feedback=remove|keep]\n"
     "    [--output-constraints=twr_bs_fxt_N,twr_bs_mxt_Nm] --out=DIR\n"
     "  Problem (OC) of the paper for one design and wind case: maximum power\n"
     "  under bounds on generator speed, platform pitch, torque, blade pitch\n"
     "  and tower-base loads, by direct transcription (trapezoidal, equidistant\n"
     "  mesh). Writes trajectory.csv and summary.json (status optimal,\n"
     "  infeasible or failed; objective, average power, defects, violation,\n"
     "  iterations, time, active constraints).\n"},
    {"evaluate",
     "one plant design's AEP and LCOE over all wind cases",
     fowtccd::cli::RunEvaluate,
     {"config", "cs", "cd", "theta_max_deg", "omega_max_radps", "plant_model", "threads", "out"},
     "fowtccd evaluate [--config=F] --cs=M --cd=M [--theta-max-deg=X] [--omega-max-radps=Y]\n"
     "    [--plant-model=direct|grid] [--threads=N] --out=DIR\n"
     "  One plant evaluation of the outer loop: the design's static stability and\n"
     "  trim, then Problem (OC) for every wind case of the config on N threads, the\n"
     "  AEP (cases that are not optimal earn nothing) and the LCOE. The models are\n"
     "  the ROM's, the only source with a plant dimension. Writes cases.csv and\n"
     "  summary.json; one line per finished case and the LCOE on stderr. An\n"
     "  unstable or untrimmable design is a result (feasible=false, reason).\n"},
    {"sweep",
     "the LCOE over a grid of designs and pitch limits; its optimum",
     fowtccd::cli::RunSweep,
     {"config", "grid", "cs_range", "cd_range", "theta_max_deg", "omega_max_radps",
      "cost_factors", "threads", "warm_start", "plot", "out"},
     "fowtccd sweep [--config=F] [--grid=NSxND] [--cs-range=MIN,MAX] [--cd-range=MIN,MAX]\n"
     "    [--theta-max-deg=T1,T2,...] [--omega-max-radps=Y] [--cost-factors=FS,FD]\n"
     "    [--threads=N] [--warm-start=true|false] [--plot] --out=DIR\n"
     "mpirun -np K fowtccd sweep ... (the same flags; --threads per process)\n"
     "  The outer loop: a plant evaluation (as evaluate) of every design of the\n"
     "  c_s x c_d grid at every pitch limit, stored in DIR/results.sqlite as it\n"
     "  finishes, so a rerun after a kill resumes and a finished sweep reruns\n"
     "  without solving. The economics are recomputed from the stored solves with\n"
     "  the current cost settings (--cost-factors over a finished store solves\n"
     "  nothing). Writes lcoe.csv (one row per design and pitch limit) and\n"
     "  summary.json (optimum per pitch limit, plants evaluated and reused);\n"
     "  --plot adds the maps of scripts/plot_sweep.py. The models are the ROM's,\n"
     "  the only source with a plant dimension (no --source). Under mpirun the\n"
     "  plants are shared out one at a time to every process; rank 0 alone writes\n"
     "  the store and the files (docs/cli.md).\n"},
    {"optimize",
     "the LCOE-optimal plant design in a few dozen evaluations",
     fowtccd::cli::RunOptimize,
     {"config", "theta_max_deg", "omega_max_radps", "cost_factors", "surrogate", "model",
      "initial", "budget", "batch", "tolerance", "threads", "warm_start", "plot", "out"},
     "fowtccd optimize [--config=F] [--theta-max-deg=T1,T2,...] [--omega-max-radps=Y]\n"
     "    [--cost-factors=FS,FD] [--surrogate=kriging|rbf] [--model=cases|lcoe]\n"
     "    [--initial=4x4|lhs:N|store] [--budget=N] [--batch=q] [--tolerance=1e-4] [--threads=N]\n"
     "    [--warm-start=true|false] [--plot] --out=DIR\n"
     "mpirun -np K fowtccd optimize ... (the same flags; --threads per process)\n"
     "  The LCOE optimum over the config's plant box in a few dozen plant evaluations:\n"
     "  an initial design, then surrogate fits and expected-improvement infill\n"
     "  (docs/optimize.md) until the best expected improvement is below the\n"
     "  tolerance times the incumbent LCOE or the budget is spent. Designs that are\n"
     "  statically unstable or untrimmable are outside the search. Every plant is\n"
     "  evaluated (as evaluate) through DIR/results.sqlite, the sweep's store, so\n"
     "  plants a sweep or an earlier run stored there are reused. One optimization\n"
     "  per pitch limit, one after another, each with its own surrogates. Writes\n"
     "  history.csv (one row per plant evaluation) and summary.json (the optimum per\n"
     "  pitch limit, evaluations, solves, reuse, stop reason); one progress line per\n"
     "  iteration on stderr; --plot adds the surrogate's LCOE map per pitch limit\n"
     "  (scripts/plot_optimize.py). Under mpirun the plants of each batch are shared\n"
     "  out over the processes (rank 0 runs the optimizer and alone writes the store\n"
     "  and the files); --batch defaults to the number of processes.\n"},
};

// One line per command, what it answers, in the order a new user runs them.
void PrintOverview() {
  std::cout << "fowtccd: control co-design of floating offshore wind turbines\n"
               "usage: fowtccd <command> [--flags]\n\n"
               "commands, in the order a new user runs them; each answers:\n";
  size_t width = 0;
  for (const Command& c : kCommands) width = std::max(width, std::strlen(c.name));
  for (const Command& c : kCommands) {
    std::cout << "  " << c.name << std::string(width + 2 - std::strlen(c.name), ' ') << c.answers
              << "\n";
  }
  std::string study, reference = "docs/cli.md";
  try {
    study = fowtccd::DefaultConfigPath();
    reference = fowtccd::ShareDir() + "/" + reference;
  } catch (const fowtccd::InputError& e) {
    study = e.what();
  }
  std::cout << "\nfowtccd <command> --help: what the command does, writes, and its flags.\n"
               "fowtccd --version: the build (also in every summary.json).\n"
               "common flags: --config=F (study YAML), --out=DIR (the results' folder)\n"
               "default study: "
            << study << "\nthe full reference: " << reference << "\n";
}

bool Takes(const Command& cmd, const std::string& flag) {
  return std::find(cmd.flags.begin(), cmd.flags.end(), flag) != cmd.flags.end();
}

// The usage text and every flag the command takes, with its help text.
void PrintUsage(const Command& cmd) {
  std::cout << cmd.usage << "\nflags:\n";
  size_t width = 0;
  for (const std::string& f : cmd.flags) {
    width = std::max(width, fowtccd::cli::FlagName(f).size());
  }
  for (const std::string& f : cmd.flags) {
    const std::string name = fowtccd::cli::FlagName(f);
    std::cout << "  " << name << std::string(width + 2 - name.size(), ' ')
              << gflags::GetCommandLineFlagInfoOrDie(f.c_str()).description << "\n";
  }
}

// "--a, --b" of gflags names.
std::string FlagList(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& f : names) out += (out.empty() ? "" : ", ") + fowtccd::cli::FlagName(f);
  return out;
}

// Sets the flags of argv[first..argc) through gflags, refusing, with one line
// naming the flag (UsageError): the flags that are unknown or that `cmd`
// does not take (all of them, in command-line order), one given twice, a missing value, a value gflags cannot read
// for the flag's type, and hexadecimal numbers (gflags and strtod read
// 0x6 as 6). Forms: --name=value, --name value, -name..., and for booleans
// --name and --noname. A word that is not a flag is an unexpected argument.
void SetFlags(const Command& cmd, int first, int argc, char** argv) {
  std::vector<std::string> seen, foreign;
  for (int i = first; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.size() < 2 || arg[0] != '-') {
      throw fowtccd::UsageError("unexpected argument '" + arg + "'");
    }
    std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
    const size_t eq = body.find('=');
    std::string name = body.substr(0, eq);
    std::replace(name.begin(), name.end(), '-', '_');
    std::optional<std::string> value;
    if (eq != std::string::npos) value = body.substr(eq + 1);
    gflags::CommandLineFlagInfo info;
    bool known = gflags::GetCommandLineFlagInfo(name.c_str(), &info);
    if (!known && !value && name.rfind("no", 0) == 0 &&
        gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &info) && info.type == "bool") {
      name = name.substr(2);
      value = "false";
      known = true;
    }
    if (!known || !Takes(cmd, name)) {
      foreign.push_back(name);
      if (known && !value && info.type != "bool") ++i;  // skip its value
      continue;
    }
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) {
      throw fowtccd::UsageError(fowtccd::cli::FlagName(name) +
                                ": given twice (give each flag once)");
    }
    seen.push_back(name);
    if (!value) {
      if (info.type == "bool") {
        value = "true";
      } else if (i + 1 < argc) {
        value = argv[++i];
      } else {
        throw fowtccd::UsageError(fowtccd::cli::FlagName(name) + ": expected a value");
      }
    }
    const bool numeric = info.type != "bool" && info.type != "string";
    if ((numeric && value->find_first_of("xX") != std::string::npos) ||
        gflags::SetCommandLineOption(name.c_str(), value->c_str()).empty()) {
      throw fowtccd::UsageError(fowtccd::cli::FlagName(name) + ": expected " +
                                (info.type == "bool" ? std::string("true or false")
                                                     : "a decimal " + info.type) +
                                ", got '" + *value + "'");
    }
  }
  if (!foreign.empty()) {
    throw fowtccd::UsageError(FlagList(foreign) +
                              (foreign.size() == 1 ? " is not a flag of '" : " are not flags of '") +
                              cmd.name + "' (it takes " + FlagList(cmd.flags) + ")");
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "help") ||
      !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    PrintOverview();
    return argc < 2 ? 2 : 0;
  }
  if (!std::strcmp(argv[1], "version") || !std::strcmp(argv[1], "--version")) {
    std::cout << "fowtccd " << fowtccd::Version() << "\n";
    return 0;
  }
  const Command* cmd = nullptr;
  for (const Command& c : kCommands) {
    if (std::string(argv[1]) == c.name) cmd = &c;
  }
  if (cmd == nullptr) {
    std::cerr << "fowtccd: unknown command '" << argv[1]
              << "' (fowtccd help lists them)\n";
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h") ||
        !std::strcmp(argv[i], "-help")) {
      PrintUsage(*cmd);
      return 0;
    }
  }
  // The flags after the command name (gflags' own help flags are ordinary
  // flags here: no command takes them).
  gflags::SetUsageMessage(cmd->usage);
  try {
    SetFlags(*cmd, 2, argc, argv);
  } catch (const fowtccd::UsageError& e) {
    std::cerr << "fowtccd " << cmd->name << ": " << e.what() << "\n";
    return 2;
  }
  try {
    return cmd->run();
  } catch (const fowtccd::UsageError& e) {
    std::cerr << "fowtccd " << cmd->name << ": " << e.what() << "\n";
    return 2;
  } catch (const fowtccd::InputError& e) {
    std::cerr << "fowtccd " << cmd->name << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fowtccd " << cmd->name << ": internal error: " << e.what()
              << "\n";
    return 3;
  }
}
