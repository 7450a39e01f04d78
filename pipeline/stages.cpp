#include "pipeline/stages.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "common/error.hpp"
#include "common/file_output.hpp"
#include "foam_cases/case_writer.hpp"
#include "io/output_dir.hpp"

namespace porepack::pipeline {
namespace fs = std::filesystem;

std::string to_string(StageKind kind) {
  switch (kind) {
    case StageKind::pack: return "pack";
    case StageKind::surfaces: return "surfaces";
    case StageKind::case_files: return "case";
    case StageKind::mesh: return "mesh";
    case StageKind::solve: return "solve";
    case StageKind::permeability: return "permeability";
  }
  return "?";
}

std::string Stage::fingerprint() const {
  // FNV-1a: short, stable across compilers and runs (std::hash is neither promised).
  std::uint64_t h = 14695981039346656037ull;
  auto add = [&h](const std::string& s) {
    for (const unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xffu) * 1099511628211ull;  // a separator no text holds
  };
  for (const auto& [k, v] : inputs) add(k), add(v);
  return fmt::format("{:016x}", h);
}

namespace {
// A value as a person reads it: numbers in their shortest exact form, strings in quotes, arrays in brackets.
std::string toml_text(const toml::node& node) {
  if (const auto* a = node.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + toml_text(*a->get(i));
    return out + "]";
  }
  if (node.is_boolean()) return node.value_or(false) ? "true" : "false";
  if (node.is_integer()) return fmt::format("{}", node.value_or(std::int64_t{0}));
  if (node.is_floating_point()) return fmt::format("{}", node.value_or(0.0));
  if (node.is_string()) return fmt::format("'{}'", node.value_or(std::string()));
  std::ostringstream s;  // tables in arrays, dates: as toml++ writes them
  node.visit([&s](const auto& x) { s << x; });
  return s.str();
}
}  // namespace

Inputs scene_keys(const scene::Scene& sc) {
  Inputs out;
  const toml::table table = toml::parse(scene::to_toml(sc), std::string_view("resolved scene"));
  for (const auto& [key, node] : table) {
    if (const auto* section = node.as_table()) {
      for (const auto& [k, v] : *section) out[fmt::format("{}.{}", key.str(), k.str())] = toml_text(v);
      continue;
    }
    out[std::string(key.str())] = toml_text(node);
  }
  if (sc.has_flow) {
    // What [flow] accuracy sets, written out: the echo leaves out the values equal to the preset's.
    out["mesh.cells_per_diameter"] = fmt::format("{}", sc.mesh.cells_per_diameter);
    out["flow.tolerance"] = fmt::format("{}", sc.flow.tolerance);
    out["flow.max_iterations"] = fmt::format("{}", sc.flow.max_iterations);
    out["flow.extrapolate"] = sc.flow.extrapolate ? "true" : "false";
    out["mesh.z_faces"] = fmt::format("'{}'", scene::name_of(sc.mesh.z_faces));  // its default follows the flow
    if (!sc.flow.tensor) out["flow.direction"] = fmt::format("'{}'", scene::name_of(sc.flow.direction));  // the echo leaves out x
  }
  return out;
}

bool flow_key_changes_mesh(const std::string& key) { return key == "flow.samples" || key == "flow.extrapolate"; }

namespace {

// The input that holds the fingerprint of stage NAME is "stage NAME".
constexpr const char* kStageInput = "stage ";

// The inputs of `all` that `keep` keeps, added to `to`.
Inputs select(const Inputs& all, const std::function<bool(const std::string&)>& keep, Inputs to = {}) {
  for (const auto& [k, v] : all)
    if (keep(k)) to[k] = v;
  return to;
}

bool is_mesh_key(const std::string& k) { return k.starts_with("mesh."); }
// Changes how fast the packing is made, not the packing.
constexpr const char* kSpeedOnlyKey = "packing.threads";
bool is_flow_key(const std::string& k) { return k.starts_with("flow."); }

}  // namespace

std::vector<Stage> stages_for(const scene::Scene& sc, bool flow_asked, int np, const std::string& version) {
  const Inputs keys = scene_keys(sc);
  std::vector<Stage> out;
  Stage pack{StageKind::pack, "pack", kPackingFolder,
             select(keys, [](const std::string& k) { return !is_mesh_key(k) && !is_flow_key(k) && k != kSpeedOnlyKey; }), {}};
  pack.inputs["porepack"] = version;
  out.push_back(pack);
  const std::string after_pack = pack.fingerprint();
  if (!sc.has_flow) return out;
  auto mesh_keys = select(keys, is_mesh_key);
  mesh_keys[std::string(kStageInput) + "pack"] = after_pack;
  mesh_keys["porepack"] = version;
  if (!flow_asked) {
    out.push_back({StageKind::surfaces, "surfaces", kSurfacesFolder, mesh_keys, {"pack"}});
    return out;
  }
  out.push_back({StageKind::case_files, "case", kCaseFolder, select(keys, is_flow_key, mesh_keys), {"pack"}});

  const int boxes = std::max(1, sc.flow.samples);
  Stage permeability{StageKind::permeability, "permeability", kCaseFolder, {{"porepack", version}}, {"case"}};
  std::vector<Stage> solves;
  for (int i = 0; i < boxes; ++i) {
    const std::string box = boxes == 1 ? std::string() : foam_cases::sample_folder(static_cast<std::size_t>(i));
    const std::string suffix = box.empty() ? std::string() : " " + box;
    const fs::path folder = box.empty() ? fs::path(kCaseFolder) : fs::path(kCaseFolder) / box;
    Stage mesh{StageKind::mesh, "mesh" + suffix, folder, select(keys, flow_key_changes_mesh, mesh_keys), {"pack"}};
    mesh.inputs["np"] = std::to_string(np);
    Stage solve{StageKind::solve, "solve" + suffix, folder, {}, {mesh.name, "case"}};
    solve.inputs = select(keys, is_flow_key);
    solve.inputs[kStageInput + mesh.name] = mesh.fingerprint();
    solve.inputs["np"] = std::to_string(np);
    solve.inputs["porepack"] = version;
    permeability.inputs[kStageInput + solve.name] = solve.fingerprint();
    permeability.after.push_back(solve.name);
    out.push_back(mesh);
    solves.push_back(solve);
  }
  // Every box meshed before any is solved: a mesh that fails stops the run before the flows' hours.
  out.insert(out.end(), solves.begin(), solves.end());
  out.push_back(permeability);
  return out;
}

const StageRecord* RunRecord::find(const std::string& name) const {
  for (const auto& s : stages)
    if (s.name == name) return &s;
  return nullptr;
}

void RunRecord::set(StageRecord r) {
  erase(r.name);
  stages.push_back(std::move(r));
}

void RunRecord::erase(const std::string& name) {
  std::erase_if(stages, [&](const StageRecord& s) { return s.name == name; });
}

void RunRecord::keep_only(const std::vector<Stage>& kept) {
  std::erase_if(stages, [&](const StageRecord& r) { return std::none_of(kept.begin(), kept.end(), [&](const Stage& s) { return s.name == r.name; }); });
}

RunRecord read_run_record(const fs::path& file) {
  RunRecord out;
  std::ifstream in(file, std::ios::binary);
  if (!in) return out;
  try {
    const auto j = nlohmann::json::parse(in);
    for (const auto& s : j.at("stages")) {
      StageRecord r;
      r.name = s.at("name").get<std::string>();
      r.fingerprint = s.at("fingerprint").get<std::string>();
      r.inputs = s.at("inputs").get<Inputs>();
      r.seconds = s.at("seconds").get<double>();
      r.finished = s.at("finished").get<std::string>();
      out.stages.push_back(std::move(r));
    }
  } catch (const nlohmann::json::exception& e) {
    throw common::InputError(fmt::format("'{}' is not a run record porepack wrote ({}); remove it to run every stage again",
                                         file.string(), e.what()));
  }
  return out;
}

void write_run_record(const fs::path& file, const RunRecord& record) {
  nlohmann::json j;
  j["about"] = "the stages porepack run finished here, each with what it depended on; a stage whose inputs change runs again";
  j["stages"] = nlohmann::json::array();
  for (const auto& s : record.stages)
    j["stages"].push_back(
        {{"name", s.name}, {"fingerprint", s.fingerprint}, {"inputs", s.inputs}, {"seconds", s.seconds}, {"finished", s.finished}});
  common::write_file_atomically(file, j.dump(2) + "\n");
}

namespace {
// A folder porepack wrote, with every file its marker lists still there.
bool whole_output(const fs::path& dir) {
  const auto record = io::read_output_record(dir);
  if (!record) return false;
  std::error_code ec;
  return std::all_of(record->files.begin(), record->files.end(), [&](const std::string& f) { return fs::exists(dir / f, ec); });
}
}  // namespace

bool stage_complete_on_disk(const fs::path& root, const Stage& stage) {
  std::error_code ec;
  const fs::path dir = root / stage.folder;
  auto has = [&](const fs::path& p) { return fs::exists(p, ec); };
  const auto extrapolate = stage.inputs.find("flow.extrapolate");
  const bool coarse = extrapolate != stage.inputs.end() && extrapolate->second == "true";
  switch (stage.kind) {
    case StageKind::pack:
    case StageKind::surfaces:
    case StageKind::case_files: return whole_output(dir);
    case StageKind::mesh: {
      auto meshed = [&](const fs::path& d) {
        return has(d / "log.checkMesh") && (has(d / "constant/polyMesh/owner") || has(d / "processor0/constant/polyMesh/owner"));
      };
      return meshed(dir) && (!coarse || meshed(dir / "coarse"));
    }
    case StageKind::solve: return has(dir / "log.simpleFoam") && (!coarse || has(dir / "coarse/log.simpleFoam"));
    case StageKind::permeability: return has(dir / "results.json");
  }
  return false;
}

namespace {

// How `now` differs from `before`: (input, what changed), one per input that differs.
std::vector<std::pair<std::string, std::string>> differences(const Inputs& before, const Inputs& now) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> names;
  for (const auto& [k, v] : before) names.insert(k);
  for (const auto& [k, v] : now) names.insert(k);
  for (const auto& k : names) {
    const auto b = before.find(k), n = now.find(k);
    const std::string old_value = b == before.end() ? "(none)" : b->second;
    const std::string new_value = n == now.end() ? "(none)" : n->second;
    if (old_value == new_value) continue;
    if (k.starts_with(kStageInput)) out.emplace_back(k, fmt::format("the {} stage's output changed", k.substr(std::strlen(kStageInput))));
    else out.emplace_back(k, fmt::format("{}: {} -> {}", k, old_value, new_value));
  }
  return out;
}

}  // namespace

std::vector<StagePlan> plan_run(const std::vector<Stage>& stages, const RunRecord& record, const OutputCheck& complete, bool force) {
  std::vector<StagePlan> out;
  std::set<std::string> running;
  for (const auto& stage : stages) {
    StagePlan p{stage, false, {}};
    const StageRecord* rec = record.find(stage.name);
    if (force) p.reasons.push_back("--force");
    if (!rec) {
      p.reasons.push_back("not run yet here (or an earlier run stopped in it)");
    } else {
      if (rec->fingerprint != stage.fingerprint()) {
        // An input that is a stage's fingerprint is said as that stage running, where it runs.
        for (auto& [key, text] : differences(rec->inputs, stage.inputs))
          if (!(key.starts_with(kStageInput) && running.count(key.substr(std::strlen(kStageInput))))) p.reasons.push_back(std::move(text));
      } else if (!complete(stage)) {
        p.reasons.push_back(fmt::format("its output in {}/ is not all there", stage.folder.string()));
      }
      for (const auto& a : stage.after)
        if (running.count(a)) p.reasons.push_back(fmt::format("the {} stage runs", a));
      if (p.reasons.empty() && rec->fingerprint != stage.fingerprint()) p.reasons.push_back("its inputs changed");
    }
    p.run = !p.reasons.empty();
    if (p.run) running.insert(stage.name);
    else p.reasons.push_back(fmt::format("unchanged since {}", rec->finished));
    out.push_back(std::move(p));
  }
  return out;
}

void check_replaceable(const fs::path& root, const std::vector<StagePlan>& plan, const std::vector<fs::path>& inputs) {
  std::error_code ec;
  for (const auto& p : plan) {
    if (!p.run || (p.stage.kind != StageKind::pack && p.stage.kind != StageKind::surfaces && p.stage.kind != StageKind::case_files)) continue;
    const fs::path dir = root / p.stage.folder;
    if (fs::exists(fs::symlink_status(dir, ec)))
      if (const auto why = io::why_not_replaceable(dir, inputs); !why.empty())
        throw common::InputError(fmt::format("the {} stage would replace {}, which porepack may not: {}", p.stage.name, dir.string(), why));
  }
}

}  // namespace porepack::pipeline
