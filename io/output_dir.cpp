#include "io/output_dir.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "common/error.hpp"

namespace porepack::io {
namespace fs = std::filesystem;

OutputDir::OutputDir(fs::path target, bool force) : target_(std::move(target)), force_(force) {
  if (target_.empty()) throw common::UsageError("output folder name is empty");
  target_ = target_.lexically_normal();
  if (target_.filename().empty()) target_ = target_.parent_path();  // "out/" -> "out"
  if (target_.filename() == "." || target_.filename() == ".." || target_.empty())
    throw common::UsageError(fmt::format("output folder '{}' must name a folder to create, not the current or parent folder",
                                         target_.string()));
  check_target();
  fs::path parent = target_.parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!fs::is_directory(parent, ec))
    throw common::InputError(fmt::format("cannot create '{}': folder '{}' does not exist", target_.string(), parent.string()));
  std::string name(".");
  name.append(target_.filename().string()).append(".tmp-XXXXXX");
  std::string templ = (parent / name).string();
  if (!mkdtemp(templ.data()))
    throw common::InputError(fmt::format("cannot create a folder in '{}': {}", parent.string(), std::strerror(errno)));
  temp_ = templ;
  // mkdtemp makes the folder 0700; give it the mode any new folder gets under the user's umask.
  const mode_t mask = umask(0);
  umask(mask);
  fs::permissions(temp_, static_cast<fs::perms>(0777 & ~mask), ec);
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void OutputDir::check_target() const {
  std::error_code ec;
  const auto st = fs::symlink_status(target_, ec);
  if (!fs::exists(st)) return;
  const bool empty_dir = fs::is_directory(st) && fs::is_empty(target_, ec);
  if (empty_dir || force_) return;
  throw common::InputError(fmt::format("'{}' exists and is not empty; give --force to replace it, or choose another folder",
                                       target_.string()));
}

void OutputDir::commit() {
  check_target();
  std::error_code ec;
  fs::path old;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    // Move the old one aside first, so that a failure leaves either the old or the new folder.
    old = temp_;
    old += ".old";
    fs::rename(target_, old, ec);
    if (ec) throw common::InternalError(fmt::format("cannot replace '{}': {}", target_.string(), ec.message()));
  }
  fs::rename(temp_, target_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, target_, ec);  // put the old folder back
    throw common::InternalError(fmt::format("cannot move output into '{}': {}", target_.string(), ec.message()));
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

}  // namespace porepack::io
