// The fowtccd subcommands. Each returns the process exit code and throws
// InputError on bad input (main prints it as one line and exits 1). main.cc
// holds the table of commands with the flags each one takes.
#ifndef FOWTCCD_APPS_FOWTCCD_COMMANDS_H_
#define FOWTCCD_APPS_FOWTCCD_COMMANDS_H_

namespace fowtccd::cli {

int RunTrim();
int RunLinearize();
int RunValidateLpv();
int RunLpvEval();
int RunWind();
int RunSolve();
int RunEvaluate();
int RunSweep();
int RunOptimize();

}  // namespace fowtccd::cli

#endif  // FOWTCCD_APPS_FOWTCCD_COMMANDS_H_
