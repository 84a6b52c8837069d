// Linear models over a regular c_s x c_d plant grid, interpolated to any
// plant design inside it (the paper's Sec. 3.4).
//
// Each grid node holds a LinearModelSet on the same winds with the same
// structure, or nothing (an infeasible design: statically unstable or
// untrimmable). At x_p = (c_s, c_d) every entry of every model, and every
// operating point, is interpolated at each training wind:
//   kLinear: bilinear in the enclosing cell (its four corners must exist);
//   kCubic:  tensor-product C1 cubic Hermite with finite-difference slopes
//            (Catmull-Rom; up to a 4 x 4 stencil, all of which must exist).
// The result is a LinearModelSet for LpvModel::Build. The plant is never
// extrapolated: a design outside the grid is an error.
#ifndef FOWTCCD_CORE_LPV_PLANT_GRID_H_
#define FOWTCCD_CORE_LPV_PLANT_GRID_H_

#include <optional>
#include <string>
#include <vector>

#include "core/linear/linear_model_set.h"
#include "core/linear/model_database.h"

namespace fowtccd {

enum class PlantInterpolation { kLinear, kCubic };
PlantInterpolation ParsePlantInterpolation(const std::string& name);

// One design of fowtccd's own database as a LinearModelSet (names from the
// model), or nullopt when the design has no models.
std::optional<LinearModelSet> DesignModelSet(const DesignModels& design,
                                             const std::string& source);

class PlantGridModels {
 public:
  // sets: c_s-major (i * n_cd + j). Throws InputError if the sets differ in
  // structure or winds, or the axes are not strictly increasing.
  PlantGridModels(std::vector<double> column_spacing_m,
                  std::vector<double> column_diameter_m,
                  std::vector<std::optional<LinearModelSet>> sets);
  static PlantGridModels FromDatabase(const ModelDatabase& db,
                                      const std::string& source);

  // The interpolated model set at (c_s, c_d). Throws InputError naming the
  // missing (infeasible) design or the grid bounds.
  LinearModelSet At(double column_spacing_m, double column_diameter_m,
                    PlantInterpolation method) const;

  const std::vector<double>& column_spacing_m() const { return cs_; }
  const std::vector<double>& column_diameter_m() const { return cd_; }
  const std::optional<LinearModelSet>& Node(int i, int j) const {
    return sets_[i * cd_.size() + j];
  }

 private:
  std::vector<double> cs_, cd_;
  std::vector<std::optional<LinearModelSet>> sets_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_LPV_PLANT_GRID_H_
