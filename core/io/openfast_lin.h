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
//
// Details of the reader:
// - Required header lines: Rotor Speed, Azimuth, and the numbers of
//   continuous, discrete and constraint states, inputs and outputs. The
//   derivative-order column is recognized from the table's header line.
// - A table is required when its count is > 0 (the state-derivative table
//   is optional, it is only checked); discrete and constraint rows are
//   checked and discarded.
// - A, B, C, D are required whenever both their dimensions are > 0 (OpenFAST
//   always writes them then); a block with a zero dimension is an empty
//   matrix. Other blocks (e.g. `dUdu:` of files written with Jacobians) are
//   skipped.
// - Numbers are Fortran E-format; the form Fortran uses for three-digit
//   exponents, `1.234-100` (no `E`), is accepted.
#ifndef FOWTCCD_CORE_IO_OPENFAST_LIN_H_
#define FOWTCCD_CORE_IO_OPENFAST_LIN_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/linear/linear_model_set.h"

namespace fowtccd {

// One row of an `Order of ...` table.
struct LinEntry {
  double op = 0;  // operating point (first value of a triple)
  bool rotating_frame = false;
  int derivative_order = 0;  // 0 when the file has no such column
  std::string description;   // e.g. "ED First time derivative of ..., rad/s"
  int line = 0;              // line of the row in its file, for messages
};

// One .lin file as written.
struct LinFile {
  std::string path;
  double rotor_speed_radps = 0;
  double azimuth_rad = 0;
  double wind_speed_mps = 0;
  bool has_wind_speed = false;   // old files lack the `Wind Speed` line
  std::vector<LinEntry> states;  // continuous states
  std::vector<LinEntry> inputs;
  std::vector<LinEntry> outputs;
  Eigen::MatrixXd A, B, C, D;  // n x n, n x m, p x n, p x m
};

// Parses one file. Throws InputError (file:line: message).
LinFile ReadLinFile(const std::string& path);

// SI factor of the unit that ends an OpenFAST output description, e.g.
// "ED TwrBsMyt, (kN-m)" -> 1e3, "ED GenSpeed, (rpm)" -> 2 pi / 60,
// "ED PtfmPitch, (deg)" -> pi / 180, "AD RtAeroFxh, (N)" -> 1 (the table is
// OpenFastUnitToSi). Empty when the description has no `(unit)` or the
// unit is unknown.
std::optional<double> LinOutputSiScale(const std::string& description);

// How states that are not kept are removed.
enum class StateReduction {
  kTruncate,     // drop rows and columns (what WEIS does)
  kResidualize,  // static condensation: set the dropped states' derivatives
                 // to zero and eliminate them (needs A_dd invertible)
};

// Which states, inputs and outputs to keep, by description prefix, and the
// names they get in the LinearModelSet (same order). A prefix matches an
// entry whose description starts with it and continues with nothing, ',',
// ' ' or '(' (so "ED TwrBsMxt" does not match "ED TwrBsMxt2, (kN-m)"); each
// must match exactly one entry, and no two prefixes the same entry.
struct LinSelection {
  std::vector<std::string> state_prefixes;
  std::vector<std::string> state_names;
  std::vector<std::string> input_prefixes;
  std::vector<std::string> input_names;
  std::vector<std::string> output_prefixes;
  std::vector<std::string> output_names;
  // Same length as output_prefixes, or empty (all required): an optional
  // output that matches nothing in a file is left out (Resolved); the
  // others must match.
  std::vector<bool> output_optional;
  StateReduction reduction = StateReduction::kTruncate;

  // This selection with the optional outputs `file` lacks removed and
  // output_optional cleared (every remaining output then required).
  LinSelection Resolved(const LinFile& file) const;

  // The paper's set for the IEA-15MW ROSCO/WEIS decks: states
  // [platform pitch rate, platform pitch, tower FA1 rate, tower FA1,
  // generator speed], inputs [wind, generator torque, collective pitch],
  // outputs mapped to fowtccd's names where OpenFAST has them
  // (PaperOutputChannels(); the aerodynamic torque optional).
  static LinSelection PaperDefault();
};

// Reads a folder of files `name.K.lin` (K = 1..n_azimuth per wind, the
// folder may hold several names, e.g. lin_00 ... lin_19), groups them by
// name, averages each group over azimuth (states, inputs, outputs and
// matrices; the generator azimuth state is deleted), reduces the states as
// selected and returns the set sorted by wind, which comes from the `Wind
// Speed` lines (a group without them is an error: its wind is unknown).
// Optional outputs are resolved on the first file read: every file must
// then have the same outputs.
// Throws InputError for mixed state orderings across files, gaps in K,
// missing selections, duplicate winds, or any file error.
LinearModelSet ReadLinFolder(const std::string& folder,
                             const LinSelection& selection);

// Averages files that belong to one wind speed (same structure required),
// then selects and reduces. Exposed for tests.
//
// 1. Average A, B, C, D and the operating points element-wise. For the
//    fixed-frame states and inputs used here this equals the MBC3 average;
//    a selected entry flagged rotating-frame is therefore an error when
//    more than one file is averaged.
// 2. Delete the generator azimuth state ("ED Variable speed generator DOF",
//    not its derivative): its column of A is ~0 and it has no equilibrium.
// 3. Select the inputs (columns of B, D) and outputs (rows of C, D;
//    selection.Resolved(files[0]): optional outputs the files lack are
//    left out).
// 4. Remove the states that are not selected (d) and keep the selected
//    ones (k), in selection order:
//      truncation:      A_kk, B_k, C_k, D;
//      residualization: A_kk - A_kd A_dd^-1 A_dk, B_k - A_kd A_dd^-1 B_d,
//                       C_k - C_d A_dd^-1 A_dk, D - C_d A_dd^-1 B_d.
//    For residualization, dropped states whose row and column of A are
//    exactly zero (e.g. HydroDyn's yaw wave-excitation states, driven only
//    by the wave input) are uncoupled from every other state and have no
//    static value; they are truncated, which leaves the dynamics of the
//    others exact. A singular or ill-conditioned A_dd otherwise is an error.
// 5. Convert the selected outputs to SI (rows of C, D and yop, see
//    LinOutputSiScale; an unknown unit is an error). States and inputs are
//    SI in OpenFAST already.
// wind_mps is the files' common Wind Speed (they must agree to 1e-6 m/s),
// 0 when they have none. If `state_names` is given it receives the
// OpenFAST descriptions of the kept states, in selection order.
LinearPoint AverageAndReduce(const std::vector<LinFile>& files,
                             const LinSelection& selection,
                             std::vector<std::string>* state_names = nullptr);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_IO_OPENFAST_LIN_H_
