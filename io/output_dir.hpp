#pragma once
// Output folders that appear whole or not at all, and that never replace what porepack did not write.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace porepack::io {

/// The file in every output folder that records what porepack wrote there (output_dir.cpp).
inline constexpr const char* kOutputMarker = ".porepack-output.json";

/// Files are written into a hidden sibling of `target` (".NAME.tmp-HOST-PID-XXXXXX") and renamed into place by
/// `commit()`; if the object is destroyed first (an error, Ctrl-C) the temporary folder is removed, so
/// nothing half written is left. One that a killed porepack left (its process gone, on this host) is removed
/// by the next OutputDir for the same target, which says so.
///
/// An existing non-empty `target` is refused (InputError) unless `force`; and even with `force` it is
/// replaced only if porepack wrote it: a folder (not a file or a link) holding porepack's marker, with
/// nothing in it but the files the marker lists and what their scripts make (`derived`, recorded at
/// commit), and holding none of `inputs` (the command's own input files and folders). Checked at
/// construction, before any work, and again at commit.
class OutputDir {
 public:
  OutputDir(std::filesystem::path target, bool force, std::vector<std::filesystem::path> inputs = {});
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where to write now (the temporary folder).
  const std::filesystem::path& path() const { return temp_; }
  /// Where the files will be after commit.
  const std::filesystem::path& target() const { return target_; }
  /// Paths that scripts written into the folder will make there (an OpenFOAM case's Allrun: its mesh,
  /// logs, time folders), relative to the folder: glob patterns (fnmatch, `*` within one name), where
  /// the name `#` stands for any positive integer. A path under a match is covered too. `--force` may
  /// replace them with the folder.
  void declare_derived(std::vector<std::string> patterns) { derived_ = std::move(patterns); }
  /// Writes the marker, then moves the temporary folder to the target (replacing it when forced).
  void commit();

 private:
  void check_target() const;
  std::filesystem::path target_, temp_;
  bool force_;
  std::vector<std::filesystem::path> inputs_;
  std::vector<std::string> derived_;
  bool committed_ = false;
};

/// What porepack's marker in a folder records: the files it wrote there and what their scripts make (patterns).
struct OutputRecord {
  std::vector<std::string> files;    ///< relative paths
  std::vector<std::string> derived;  ///< OutputDir::declare_derived's patterns
};
/// The record of `folder`, or none if it has no marker or one that is not porepack's (`why` then says which).
std::optional<OutputRecord> read_output_record(const std::filesystem::path& folder, std::string* why = nullptr);

/// Why porepack may not replace `folder` (empty if it may): it is not a folder, it has no marker, it
/// holds files porepack did not write (named), or it holds one of `inputs`.
std::string why_not_replaceable(const std::filesystem::path& folder, const std::vector<std::filesystem::path>& inputs);

/// Whether `dir` holds an output made from the scene `resolved_toml`: its scene.toml gives the same keys and values,
/// the sections in `leave_out` aside (scene::same_scene_text). `--reuse` keeps such an output.
bool made_from_scene(const std::filesystem::path& dir, const std::string& resolved_toml, const std::vector<std::string>& leave_out = {});

}  // namespace porepack::io
