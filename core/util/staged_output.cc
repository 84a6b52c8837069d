#include "core/util/staged_output.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/util/error.h"

namespace fowtccd {
namespace fs = std::filesystem;

StagedOutput::StagedOutput(std::string directory)
    : directory_(std::move(directory)) {
  if (directory_.empty()) throw InputError("output: a folder is required");
}

void StagedOutput::Add(const std::string& name, std::string content) {
  if (name.empty() || name.find('/') != std::string::npos) {
    throw std::logic_error("StagedOutput::Add: bad file name '" + name + "'");
  }
  files_.emplace_back(name, std::move(content));
}

void StagedOutput::Commit() {
  std::error_code ec;
  const fs::path dir(directory_);
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
    throw InputError(directory_ + ": exists and is not a folder");
  }
  fs::create_directories(dir, ec);
  if (ec) {
    throw InputError(directory_ + ": cannot create output folder: " +
                     ec.message());
  }
  std::vector<fs::path> temps;
  auto cleanup = [&temps]() {
    std::error_code ignored;
    for (const auto& t : temps) fs::remove(t, ignored);
  };
  for (const auto& [name, content] : files_) {
    const fs::path tmp = dir / ("." + name + ".partial");
    temps.push_back(tmp);
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) {
      cleanup();
      throw InputError((dir / name).string() + ": cannot write file");
    }
  }
  for (size_t i = 0; i < files_.size(); ++i) {
    fs::rename(temps[i], dir / files_[i].first, ec);
    if (ec) {
      cleanup();
      throw InputError((dir / files_[i].first).string() +
                       ": cannot move into place: " + ec.message());
    }
  }
}

}  // namespace fowtccd
