// The canonical text of a study config's solve-relevant settings: the key
// under which the results store keeps a sweep's plants
// (core/outer/results_store.h).
//
// Text. The study file merged over its chain of bases (YamlSection::LoadFile,
// the reading LoadStudyConfig does; the `base` key is not in it, so a variant
// file and a full copy with the same values have one text), without what
// cannot change a result (the
// `cost` section: economics are recomputed from stored solves; `name`;
// `linearization.threads`; the two tables' paths, whose contents are hashed
// below), emitted with every map's keys sorted recursively (YAML::Emitter,
// block style) and every number as its value (the shortest text that reads
// back as the same double: `0.785` and `0.7850` are one setting): comments, blank lines, key order and how a number is
// written do not change it; any other value does.
// Then two lines for the rotor-performance table the config names
// (turbine.rotor.performance_table, resolved relative to the file of the
// chain that names it):
//   rotor_table_fnv1a=<16 hex digits>   FNV-1a 64 of the file's bytes
//   rotor_table_bytes=<size>
// and two more, peak_shaving_table_fnv1a= and peak_shaving_table_bytes=, for
// the schedule's peak-shaving table (turbine.schedule.peak_shaving_table),
// so a changed table changes the key although its path does not.
#ifndef FOWTCCD_CORE_CONFIG_CANONICAL_SETTINGS_H_
#define FOWTCCD_CORE_CONFIG_CANONICAL_SETTINGS_H_

#include <string>

namespace fowtccd {

// Throws InputError naming the file for an unreadable or malformed YAML (as
// YamlSection::LoadFile: every file of the chain) or an unreadable rotor or
// peak-shaving table.
std::string CanonicalSettingsText(const std::string& config_path);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_CONFIG_CANONICAL_SETTINGS_H_
