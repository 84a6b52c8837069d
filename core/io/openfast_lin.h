// Reader for OpenFAST linearization (.lin) text files.
//
// Format (OpenFAST v2/v3 `.lin`, see ../shared/reference/FORMULATION.md):
// header with `key: value` simulation information (Wind Speed absent in old
// files), tables `Order of continuous states:`, `Order of continuous state
// derivatives:`, discrete, constraint, `Order of inputs:`, `Order of
// outputs:` (each a title line, two header lines, one row per entry; rows
// `index  operating-point  T|F  [derivative-order]  description`;
// orientation rows carry three comma-separated operating-point values),
// then `Linearized state matrices:` and blocks `A: n x n`, `B: n x m`,
// `C: p x n`, `D: p x m`.
//
// Every malformed input is an InputError naming the file and the line:
// `*****` overflow fields, dimension mismatches, truncated files, missing
// blocks, non-numbers.
#ifndef FOWTCCD_CORE_IO_OPENFAST_LIN_H_
#define FOWTCCD_CORE_IO_OPENFAST_LIN_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/lpv/linear_model_set.h"

namespace fowtccd {

// One row of an `Order of ...` table.
struct LinEntry {
  double op = 0;                 // operating point (first value of a triple)
  bool rotating_frame = false;
  int derivative_order = 0;      // 0 when the file has no such column
  std::string description;       // e.g. "ED First time derivative of ..., rad/s"
};

// One .lin file as written.
struct LinFile {
  std::string path;
  double rotor_speed_radps = 0;
  double azimuth_rad = 0;
  double wind_speed_mps = 0;
  bool has_wind_speed = false;     // old files lack the `Wind Speed` line
  std::vector<LinEntry> states;    // continuous states
  std::vector<LinEntry> inputs;
  std::vector<LinEntry> outputs;
  Eigen::MatrixXd A, B, C, D;      // D may be empty if the file has none
};

// Parses one file. Throws InputError (file:line: message).
LinFile ReadLinFile(const std::string& path);

// How states that are not kept are removed.
enum class StateReduction {
  kTruncate,     // drop rows and columns (what WEIS does)
  kResidualize,  // static condensation: set the dropped states' derivatives
                 // to zero and eliminate them (needs A_dd invertible)
};

// Which states, inputs and outputs to keep, by description prefix, and the
// names they get in the LinearModelSet (same order). A prefix matches an
// entry whose description starts with it; each must match exactly one.
struct LinSelection {
  std::vector<std::string> state_prefixes;
  std::vector<std::string> state_names;
  std::vector<std::string> input_prefixes;
  std::vector<std::string> input_names;
  std::vector<std::string> output_prefixes;
  std::vector<std::string> output_names;
  StateReduction reduction = StateReduction::kTruncate;

  // The paper's set for the IEA-15MW ROSCO/WEIS decks: states
  // [platform pitch rate, platform pitch, tower FA1 rate, tower FA1,
  // generator speed], inputs [wind, generator torque, collective pitch],
  // outputs mapped to fowtccd's names where OpenFAST has them.
  static LinSelection PaperDefault();
};

// Reads a folder of files `name.K.lin` (K = 1..n_azimuth per wind, the
// folder may hold several names, e.g. lin_00 ... lin_19), groups them by
// wind speed (from the `Wind Speed` line, else by file stem order), averages
// each group over azimuth (states, inputs, outputs and matrices; the
// generator azimuth state is deleted), reduces the states as selected and
// returns the set sorted by wind. Throws InputError for mixed state
// orderings across files, missing selections, duplicate winds, or any file
// error.
LinearModelSet ReadLinFolder(const std::string& folder,
                             const LinSelection& selection);

// Averages files that belong to one wind speed (same structure required),
// then selects and reduces. Exposed for tests.
LinearPoint AverageAndReduce(const std::vector<LinFile>& files,
                             const LinSelection& selection,
                             std::vector<std::string>* state_names = nullptr);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_IO_OPENFAST_LIN_H_
