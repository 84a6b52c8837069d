#include "core/util/staged_output.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <system_error>

#include "core/util/error.h"

namespace fowtccd {
namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestHeader = "fowtccd output 1";

std::string ErrnoText(int e) { return std::strerror(e); }

// Writes `content` to the open file `fd`, fsyncs and closes it; returns 0
// or errno (the descriptor closed either way).
int WriteDurablyTo(int fd, const std::string& content) {
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      return e;
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    return e;
  }
  return ::close(fd) == 0 ? 0 : errno;
}

// Writes `content` to a new file `path` and fsyncs it; returns 0 or errno.
int WriteDurably(const fs::path& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return errno;
  return WriteDurablyTo(fd, content);
}

// fsyncs a folder (its entries); returns 0 or errno.
int SyncFolder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return rc;
}

// Throws unless `dir` (an existing folder) may be replaced: it is empty, or
// it has our manifest and holds only the files listed there.
void CheckReplaceable(const fs::path& dir) {
  std::error_code ec;
  std::vector<std::string> entries;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    entries.push_back(it->path().filename().string());
  }
  if (ec) {
    throw InputError(dir.string() + ": cannot read output folder: " + ec.message());
  }
  if (entries.empty()) return;
  const std::string refuse =
      ": not replacing a folder fowtccd did not write (choose another output folder, or "
      "empty or remove this one)";
  std::ifstream in(dir / StagedOutput::kManifest);
  std::string line;
  if (!in || !std::getline(in, line) || line != kManifestHeader) {
    throw InputError(dir.string() + refuse);
  }
  std::set<std::string> listed;
  while (std::getline(in, line)) listed.insert(line);
  for (const std::string& e : entries) {
    if (e != StagedOutput::kManifest && !listed.count(e)) {
      throw InputError(dir.string() + ": holds '" + e +
                       "', which is not one of fowtccd's files" + refuse);
    }
  }
}

}  // namespace

StagedOutput::StagedOutput(std::string directory)
    : directory_(std::move(directory)) {
  if (directory_.empty()) throw InputError("output: a folder is required");
}

void StagedOutput::Add(const std::string& name, std::string content) {
  if (name.empty() || name == "." || name == ".." ||
      name.find('/') != std::string::npos || name == kManifest) {
    throw std::logic_error("StagedOutput::Add: bad file name '" + name + "'");
  }
  for (const auto& f : files_) {
    if (f.first == name) {
      throw std::logic_error("StagedOutput::Add: '" + name + "' added twice");
    }
  }
  files_.emplace_back(name, std::move(content));
}

void StagedOutput::Commit() {
  std::error_code ec;
  fs::path dir = fs::path(directory_).lexically_normal();
  if (dir.filename().empty()) dir = dir.parent_path();  // "out/" -> "out"
  if (fs::is_symlink(dir, ec)) {  // replace the folder the link points to
    dir = fs::canonical(dir, ec);
    if (ec) {
      throw InputError(directory_ + ": cannot resolve the link: " + ec.message());
    }
  }
  const fs::file_status st = fs::status(dir, ec);
  const bool existed = fs::exists(st);
  if (existed && !fs::is_directory(st)) {
    throw InputError(directory_ + ": exists and is not a folder");
  }
  if (existed) CheckReplaceable(dir);
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) {
    throw InputError(parent.string() + ": cannot create output folder: " +
                     ec.message());
  }

  std::string pattern = (parent / (dir.filename().string() + ".tmp-XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) {
    throw InputError(directory_ + ": cannot create a temporary folder beside it: " +
                     ErrnoText(errno));
  }
  const fs::path tmp(pattern);
  // mkdtemp makes the folder 0700; give it the mode mkdir would.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(tmp.c_str(), 0777 & ~mask);
  auto fail = [&](const std::string& what, int e) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw InputError(what + ": " + ErrnoText(e));
  };

  std::string manifest = std::string(kManifestHeader) + "\n";
  for (const auto& f : files_) manifest += f.first + "\n";
  const int n = static_cast<int>(files_.size());
  for (int i = 0; i <= n; ++i) {
    const std::string& name = i < n ? files_[i].first : std::string(kManifest);
    const int e = fail_at_ == i ? EIO
                                : WriteDurably(tmp / name, i < n ? files_[i].second : manifest);
    if (e) fail((dir / name).string() + ": cannot write file", e);
  }
  if (const int e = SyncFolder(tmp)) fail(tmp.string() + ": cannot sync folder", e);

  if (fail_at_ == n + 1) fail(directory_ + ": cannot move the new files into place", EIO);
  if (!existed) {
    if (::rename(tmp.c_str(), dir.c_str()) != 0) {
      fail(directory_ + ": cannot move the new files into place", errno);
    }
  } else {
    if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) != 0) {
      const int e = errno;
      fail(directory_ + (e == EINVAL || e == ENOSYS
                             ? ": cannot replace the folder atomically (the file "
                               "system lacks renameat2 RENAME_EXCHANGE)"
                             : ": cannot replace the folder"),
           e);
    }
    // The previous run now sits at the temporary name. The new files are in
    // place; removing the old ones is best effort.
    fs::remove_all(tmp, ec);
  }
  SyncFolder(parent);  // the swap is done; syncing it is best effort
}

void ReplaceFileDurably(const std::string& dir, const std::string& name,
                        const std::string& text) {
  const fs::path final_path = fs::path(dir) / name;
  // A name of its own (mkstemp): two writers never share a temporary.
  std::string tmp_name = (fs::path(dir) / ("." + name + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmp_name.data());
  if (fd < 0) {
    throw InputError(final_path.string() + ": cannot write: " + ErrnoText(errno));
  }
  // mkstemp creates it 0600; the file is the user's result, readable by all.
  ::fchmod(fd, 0644);
  const fs::path tmp = tmp_name;
  int e = WriteDurablyTo(fd, text);
  if (e == 0 && ::rename(tmp.c_str(), final_path.c_str()) != 0) e = errno;
  if (e != 0) {
    ::unlink(tmp.c_str());
    throw InputError(final_path.string() + ": cannot write: " + ErrnoText(e));
  }
  e = SyncFolder(dir);
  if (e != 0) throw InputError(dir + ": cannot sync the folder: " + ErrnoText(e));
}

}  // namespace fowtccd
