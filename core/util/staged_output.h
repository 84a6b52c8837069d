// All-or-nothing output of a command's files.
//
// A command adds every file it produces to a StagedOutput and calls Commit()
// once at the end. Nothing touches the output folder DIR before Commit().
// Commit() replaces DIR as one unit, so DIR holds exactly one run's files,
// the previous run's or this one's, never a mix and never a partial file:
//   1. every file, and the manifest MANIFEST listing them, is written into a
//      fresh sibling folder DIR.tmp-XXXXXX and fsynced, then the folder;
//   2. if DIR does not exist, DIR.tmp-XXXXXX is renamed to DIR; otherwise the
//      two are swapped in one step (renameat2 RENAME_EXCHANGE, Linux) and
//      the old run, now at the temporary name, is removed;
//   3. the parent folder is fsynced.
// A failure before the swap removes the temporary folder and leaves DIR as
// it was. An existing DIR is replaced only if it is empty or was written by
// fowtccd (it has the manifest, and every entry in it is listed there);
// otherwise Commit() refuses and touches nothing, so a mistyped --out never
// deletes a user's folder.
//
// Files meant to outlive a run (e.g. a store kept across runs) are not
// supported yet; they would be listed in the manifest as persistent and
// moved (rename, same file system) from DIR into the temporary folder just
// before the swap, and back if the swap fails.
#ifndef FOWTCCD_CORE_UTIL_STAGED_OUTPUT_H_
#define FOWTCCD_CORE_UTIL_STAGED_OUTPUT_H_

#include <string>
#include <utility>
#include <vector>

namespace fowtccd {

class StagedOutput {
 public:
  // Name of the manifest: a first line "fowtccd output 1", then one staged
  // file name per line.
  static constexpr const char* kManifest = ".fowtccd-manifest";

  explicit StagedOutput(std::string directory);

  // Stages `content` as `directory/name` (name may not contain '/', be "."
  // or "..", be the manifest's name, or repeat an earlier name).
  void Add(const std::string& name, std::string content);

  // Replaces the directory by the staged files as described above. Throws
  // InputError naming the path if the folder cannot be written or replaced;
  // then the directory is as before and no temporary folder is left.
  void Commit();

  const std::string& directory() const { return directory_; }

  // For tests: makes Commit() fail as if writing its k-th file (0-based,
  // the manifest is file number size()) failed, or, for k = size() + 1,
  // as if the final swap failed. Negative: no failure.
  void FailAtStepForTesting(int k) { fail_at_ = k; }

 private:
  std::string directory_;
  std::vector<std::pair<std::string, std::string>> files_;
  int fail_at_ = -1;
};

// One file replaced in place, for folders whose other files outlive a run
// (the outer loop's store): `text` is written to a temporary of its own,
// dir/.NAME.tmp-XXXXXX (mkstemp), and fsynced,
// renamed over dir/NAME, and the folder fsynced, so a reader sees the old
// file or the new one, never a partial one. Throws InputError naming the
// path on failure (the temporary removed, dir/NAME as before).
void ReplaceFileDurably(const std::string& dir, const std::string& name,
                        const std::string& text);

}  // namespace fowtccd

#endif  // FOWTCCD_CORE_UTIL_STAGED_OUTPUT_H_
