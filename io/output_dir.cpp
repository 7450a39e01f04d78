#include "io/output_dir.hpp"

#include <fnmatch.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "scene/scene.hpp"

namespace porepack::io {
namespace fs = std::filesystem;

namespace {

// Every path in `dir`, relative to it, without following links (a link is a path of its own).
std::vector<std::string> relative_paths(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, fs::directory_options::none, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const auto st = it->symlink_status(ec);
    if (fs::is_directory(st)) continue;  // a folder is covered by what is in it
    out.push_back(it->path().lexically_relative(dir).generic_string());
  }
  if (ec) throw common::InputError(fmt::format("cannot read folder '{}': {}", dir.string(), ec.message()));
  std::sort(out.begin(), out.end());
  return out;
}

bool positive_integer(const std::string& name) {
  return !name.empty() && name[0] != '0' && std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// `path` (relative, generic) or one of its parent folders matches `pattern` name by name.
bool covered_by(const std::string& path, const std::string& pattern) {
  std::vector<std::string> names, pats;
  for (auto [s, v] : {std::pair{&path, &names}, std::pair{&pattern, &pats}}) {
    std::stringstream in(*s);
    std::string part;
    while (std::getline(in, part, '/')) v->push_back(part);
  }
  if (pats.empty() || pats.size() > names.size()) return false;
  for (std::size_t i = 0; i < pats.size(); ++i) {
    const bool ok = pats[i] == "#" ? positive_integer(names[i]) : fnmatch(pats[i].c_str(), names[i].c_str(), FNM_PERIOD) == 0;
    if (!ok) return false;
  }
  return true;
}

bool is_within(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(inner, ec);
  if (ec) return false;
  const fs::path b = fs::weakly_canonical(outer, ec);
  if (ec) return false;
  auto ia = a.begin();
  for (auto ib = b.begin(); ib != b.end(); ++ib, ++ia) {
    if (ib->empty()) continue;  // a trailing separator
    if (ia == a.end() || *ia != *ib) return false;
  }
  return true;
}

}  // namespace

std::optional<OutputRecord> read_output_record(const fs::path& folder, std::string* why) {
  auto fail = [&](std::string text) -> std::optional<OutputRecord> {
    if (why) *why = std::move(text);
    return std::nullopt;
  };
  const fs::path marker = folder / kOutputMarker;
  std::ifstream in(marker);
  if (!in) return fail(fmt::format("porepack did not write it (it has no {})", kOutputMarker));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return fail(fmt::format("its {} is not porepack's", marker.string()));
  }
  if (!j.is_object() || !j.contains("files") || !j["files"].is_array()) return fail(fmt::format("its {} is not porepack's", marker.string()));
  OutputRecord record;
  for (const auto& f : j["files"])
    if (f.is_string()) record.files.push_back(f.get<std::string>());
  if (j.contains("derived") && j["derived"].is_array())
    for (const auto& p : j["derived"])
      if (p.is_string()) record.derived.push_back(p.get<std::string>());
  return record;
}

std::string why_not_replaceable(const fs::path& folder, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  const auto st = fs::symlink_status(folder, ec);
  if (fs::is_symlink(st)) return "it is a link, not a folder porepack wrote";
  if (!fs::is_directory(st)) return "it is a file, not a folder porepack wrote";
  for (const auto& in : inputs)
    if (!in.empty() && is_within(in, folder)) return fmt::format("it holds this command's input '{}'", in.string());
  std::string why;
  const auto record = read_output_record(folder, &why);
  if (!record) return why;
  const std::set<std::string> written(record->files.begin(), record->files.end());
  const auto& derived = record->derived;
  std::vector<std::string> foreign;
  for (const auto& p : relative_paths(folder)) {
    if (p == kOutputMarker || written.count(p)) continue;
    if (std::any_of(derived.begin(), derived.end(), [&](const std::string& d) { return covered_by(p, d); })) continue;
    foreign.push_back(p);
  }
  if (foreign.empty()) return {};
  const std::size_t shown = std::min<std::size_t>(foreign.size(), 5);
  return fmt::format("it holds {} file{} porepack did not write ({}{})", foreign.size(), foreign.size() == 1 ? "" : "s",
                     fmt::join(foreign.begin(), foreign.begin() + static_cast<std::ptrdiff_t>(shown), ", "),
                     foreign.size() > shown ? ", ..." : "");
}

namespace {

std::string host_name() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) return "host";
  std::string h(host);
  std::replace(h.begin(), h.end(), '-', '_');  // the name's fields are separated by '-'
  return h.empty() ? "host" : h;
}

// Removes the temporary folders that an earlier porepack on this host, killed before it could clean up (SIGKILL,
// a crash, a power cut), left beside `target`: ".NAME.tmp-HOST-PID-XXXXXX" (and its ".old") whose process is gone.
// Only this host's, since a process of another machine sharing the folder cannot be seen from here.
void remove_stale_temporaries(const fs::path& parent, const std::string& name, const std::string& host) {
  const std::string prefix = "." + name + ".tmp-" + host + "-";
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind(prefix, 0) != 0 || !e.is_directory(ec)) continue;
    const std::string rest = n.substr(prefix.size());  // PID-XXXXXX or PID-XXXXXX.old
    const auto dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || dash > 9 || rest.find_first_not_of("0123456789") != dash) continue;
    const std::string suffix = rest.substr(dash + 1);
    if (suffix.size() != 6 && !(suffix.size() == 10 && suffix.substr(6) == ".old")) continue;
    const long pid = std::stol(rest.substr(0, dash));
    if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to tell
    fs::remove_all(e.path(), ec);
    if (!ec)
      fmt::print(stderr, "porepack: removed '{}', left by a porepack that was killed (process {} is gone)\n", e.path().string(), pid);
  }
}

}  // namespace

OutputDir::OutputDir(fs::path target, bool force, std::vector<fs::path> inputs)
    : target_(std::move(target)), force_(force), inputs_(std::move(inputs)) {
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
  const std::string host = host_name();
  remove_stale_temporaries(parent, target_.filename().string(), host);
  std::string name(".");
  name.append(target_.filename().string()).append(fmt::format(".tmp-{}-{}-XXXXXX", host, ::getpid()));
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
  if (fs::is_directory(st) && fs::is_empty(target_, ec)) return;
  const std::string why = why_not_replaceable(target_, inputs_);
  if (why.empty() && force_) return;
  if (why.empty())
    throw common::InputError(fmt::format("'{}' exists and is not empty; give --force to replace it (porepack wrote it), or choose another "
                                         "folder",
                                         target_.string()));
  throw common::InputError(fmt::format("'{}' exists and porepack will not replace it{}: {}; choose another folder", target_.string(),
                                       force_ ? ", --force or not" : " (--force would not either)", why));
}

void OutputDir::commit() {
  {
    const nlohmann::json marker = {{"written_by", "porepack"}, {"version", POREPACK_VERSION}, {"files", relative_paths(temp_)},
                                   {"derived", derived_}};
    common::write_file(temp_ / kOutputMarker, marker.dump(1) + "\n");
  }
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

bool made_from_scene(const std::filesystem::path& dir, const std::string& resolved_toml, const std::vector<std::string>& leave_out) {
  const auto existing = common::read_text_file(dir / "scene.toml");
  return existing && scene::same_scene_text(*existing, resolved_toml, leave_out);
}

}  // namespace porepack::io
