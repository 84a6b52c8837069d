// All-or-nothing output of a command's files.
//
// A command adds every file it produces to a StagedOutput and calls Commit()
// once at the end. Nothing touches the output folder before Commit(); Commit()
// writes each file to a hidden temporary beside its final name and renames
// them into place only when all were written, so a failure (a throw anywhere
// before or during Commit) leaves no partial or corrupted file in the folder.
#ifndef FOWTCCD_CORE_UTIL_STAGED_OUTPUT_H_
#define FOWTCCD_CORE_UTIL_STAGED_OUTPUT_H_

#include <string>
#include <utility>
#include <vector>

namespace fowtccd {

class StagedOutput {
 public:
  explicit StagedOutput(std::string directory);

  // Stages `content` as `directory/name` (name may not contain '/').
  void Add(const std::string& name, std::string content);

  // Creates the directory if needed and writes every staged file. Throws
  // InputError (naming the path) if the folder cannot be created or a file
  // cannot be written; in that case no staged file is left behind.
  void Commit();

  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_STAGED_OUTPUT_H_
