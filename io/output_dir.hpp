#pragma once
// Output folders that appear whole or not at all.
#include <filesystem>

namespace porepack::io {

/// Files are written into a hidden sibling of `target` (".NAME.tmp-XXXXXX") and renamed into place by
/// `commit()`; if the object is destroyed first (an error, Ctrl-C) the temporary folder is removed, so
/// nothing half written is left. An existing non-empty `target` is refused (InputError) unless `force`,
/// checked both at construction, before any work, and again at commit.
class OutputDir {
 public:
  OutputDir(std::filesystem::path target, bool force);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where to write now (the temporary folder).
  const std::filesystem::path& path() const { return temp_; }
  /// Where the files will be after commit.
  const std::filesystem::path& target() const { return target_; }
  /// Moves the temporary folder to the target (replacing it when forced).
  void commit();

 private:
  void check_target() const;
  std::filesystem::path target_, temp_;
  bool force_;
  bool committed_ = false;
};

}  // namespace porepack::io
