// One row of a whitespace-separated numeric table file (the peak-shaving and
// capital-cost tables): '#' starts a comment, a blank line is no row.
#ifndef FOWTCCD_CORE_CONFIG_TABLE_ROW_H_
#define FOWTCCD_CORE_CONFIG_TABLE_ROW_H_

#include <string>

namespace fowtccd {

// False for a blank or comment-only line; else reads exactly n finite
// numbers into v, or throws InputError "path:line: expected n (finite)
// numbers: <columns>" naming what was found.
bool ReadTableRow(std::string line, const std::string& path, int number, int n,
                  const std::string& columns, double* v);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_CONFIG_TABLE_ROW_H_
