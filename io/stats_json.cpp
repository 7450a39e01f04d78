#include "io/stats_json.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/file_output.hpp"

namespace porepack::io {
namespace {

constexpr const char* kAxisNames[3] = {"x", "y", "z"};

using nlohmann::ordered_json;

}  // namespace

std::string stats_json(const analysis::Measurements& m, const RunInfo& info) {
  ordered_json j;
  j["porepack_version"] = POREPACK_VERSION;
  j["stage"] = info.stage;
  j["count"] = m.count;
  j["seed"] = info.seed;
  j["domain"] = {{"size", {info.domain.size_x, info.domain.size_y}}, {"height", info.domain.height}, {"top", m.top}};
  j["initial_porosity_eq_3_3"] = info.initial_porosity_eq_3_3;
  j["mean_diameter"] = m.mean_diameter;
  j["sauter_diameter"] = m.sauter_diameter;
  j["porosity"] = m.porosity;
  j["porosity_window"] = {m.window().z_lo, m.window().z_hi};
  j["porosity_whole"] = m.porosity_whole;
  const auto& in = m.interior;
  j["interior"] = {{"window", {in.window.z_lo, in.window.z_hi}},
                   {"porosity", in.porosity},
                   {"reference_slab_porosity", in.reference},
                   {"margins", {in.margins.z_lo, in.margins.z_hi}},
                   {"margins_porosity", in.margins_porosity},
                   {"rule", fmt::format("the bulk window (porosity_window) is the stationary interior: slabs of {:g} D from [analysis] margin "
                                        "above the floor; the top layer is the run of slabs at the top each more than {:g} looser than the "
                                        "lower half's median; the interior ends below it, [analysis] margin below the top at the latest (margins)",
                                        analysis::kInteriorSlabDiameters, analysis::kInteriorLooserBy)}};
  j["top_layer"] = {{"thickness", in.top_layer_thickness()},
                    {"thickness_diameters", in.top_layer_thickness() / m.mean_diameter},
                    {"porosity", in.top_layer_porosity}};
  const auto& c = m.coordination;
  j["coordination_mean"] = c.mean;
  j["coordination_spheres"] = c.spheres;
  j["coordination_histogram"] = c.histogram;
  j["contact_tolerance"] = m.contacts.tolerance;
  j["contact_rule"] = "gap <= contact_tolerance * (r_i + r_j); spheres with centres in porosity_window; rattlers included";
  ordered_json classes = ordered_json::array();
  for (const auto& rc : c.by_radius)
    classes.push_back({{"r_lo", rc.r_lo}, {"r_hi", rc.r_hi}, {"spheres", rc.spheres}, {"mean", rc.mean}, {"histogram", rc.histogram}});
  j["coordination_by_radius"] = classes;
  j["floor_contacts"] = m.floor_contacts;
  j["contact_pairs"] = m.contacts.pairs;
  j["overlapping_pairs"] = m.contacts.overlapping_pairs;
  j["max_overlap_relative"] = m.contacts.max_overlap_relative;
  j["max_floor_penetration_relative"] = m.contacts.max_floor_penetration_relative;
  if (m.rdf) {
    j["rdf"] = {{"file", "rdf.csv"}, {"unit", "mean_diameter"}, {"bin", m.rdf->bin}, {"max", m.rdf->max_used},
                {"centres", m.rdf->centres}, {"reference_spheres", m.rdf->reference_spheres},
                {"relative_error_at_1", m.rdf->relative_error},
                {"error_rule", "reference_spheres: a random subset of the centres, as many as [analysis] rdf_error asks in the bin at one "
                               "mean diameter (1 / sqrt of an ideal gas's expected pairs there, Poisson); relative_error_at_1 is what they give"}};
  }
  if (const auto& r = info.rearrangement) {
    ordered_json reg = ordered_json::object();
    for (const auto& [k, v] : r->registered) reg[k] = v;
    j["rearrangement"] = {{"registered", reg},
                          {"moves", r->moves},
                          {"kicks", r->kicks},
                          {"shrunk_spheres", r->shrunk_spheres},
                          {"shrinks", r->shrinks},
                          {"volume_lost_fraction", r->volume_lost_fraction},
                          {"failed_descents", r->failed_descents},
                          {"sites_found", r->sites_found},
                          {"stopped_descents", r->stopped_descents},
                          {"size_classes", r->size_classes},
                          {"threads", r->threads},
                          {"settled_again", r->settled_again},
                          {"removed_spheres", r->removed},
                          {"stability_violations", r->stability_violations}};
    auto travel = [](const packer::RearrangementStats::Travel& t) {
      return ordered_json{{"lateral_rms", t.lateral_rms}, {"vertical_mean", t.vertical_mean}, {"vertical_rms", t.vertical_rms}};
    };
    j["rearrangement"]["travel"] = {{"unit", "m"}, {"freeing", travel(r->freeing)}, {"descent", travel(r->descent)},
                                    {"choice", travel(r->choice)}, {"total", travel(r->total)}};
  }
  if (const auto& cal = info.calibration) {
    ordered_json pilots = ordered_json::array();
    for (const auto& [index, porosity] : cal->pilots) pilots.push_back({{"porosity_index", index}, {"porosity", porosity}});
    j["calibration"] = {{"target_porosity", cal->target}, {"porosity_index", cal->porosity_index}, {"achieved_porosity", m.porosity},
                        {"pilots", pilots}};
  }
  if (const auto& co = info.correlation) {
    const auto& f = co->field;
    ordered_json cj = {{"lengths", {co->length_x, co->length_y, co->length_z}},
                      {"field", {{"nodes", {f.nodes_x, f.nodes_y, f.nodes_z}}, {"embedded_nodes_z", f.embedded_nz},
                                 {"embeddings_tried", f.embeddings_tried}, {"min_eigenvalue_ratio", f.min_eigenvalue},
                                 {"z_stretch", f.z_stretch}, {"seconds", f.seconds}}}};
    const std::array<double, 3> lengths{co->length_x, co->length_y, co->length_z};
    auto num = [](double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(); };
    auto fits = [&](const analysis::RadiusCorrelation& r) {
      ordered_json out;
      for (int a = 0; a < 3; ++a) {
        const auto& fit = r.fit[static_cast<std::size_t>(a)];
        out[kAxisNames[a]] = {{"amplitude", fit.amplitude}, {"length", fit.length}, {"rho_at_l", num(r.at(a, lengths[static_cast<std::size_t>(a)]))}};
      }
      return out;
    };
    cj["placement"] = co->placement;
    if (co->placement == "even_solid" && co->vertical_scale) {
      cj["vertical_scale"] = {{"value", *co->vertical_scale}, {"from", co->depth_pilot ? "pilot" : "scene"}};
      if (const auto& p = co->depth_pilot)
        cj["vertical_scale"]["pilot"] = {{"spheres", p->spheres}, {"width", p->width},
                                         {"porosity", p->measured ? ordered_json(p->porosity) : ordered_json()}};
    }
    if (co->initial) cj["placed_fit"] = fits(*co->initial);
    if (m.radius_correlation) {
      cj["window"] = {m.window().z_lo, m.window().z_hi};
      cj["packed_fit"] = fits(*m.radius_correlation);
      if (const auto& ref = m.radius_correlation_reference) {
        // What the same estimator gives on the field itself in this window, and how much of it the packing keeps.
        ordered_json reference, kept;
        for (std::size_t a = 0; a < 3; ++a) {
          reference[kAxisNames[a]] = {{"amplitude", ref->fit[a].amplitude}, {"length", ref->fit[a].length}, {"rho_at_l", num(ref->rho_at_l[a])}};
          kept[kAxisNames[a]] = num(ref->retained[a]);
        }
        cj["mean_covariance"] = ref->mean_covariance;
        cj["field_fit"] = reference;
        cj["retained_at_l"] = kept;
      }
      cj["depth_ratio"] = m.top / info.domain.height;  // packed top over the initial depth Z
      cj["file"] = "radius_correlation.csv";
    }
    j["correlation"] = cj;
  }
  ordered_json t = ordered_json::object();
  for (const auto& [k, v] : info.timings) t[k] = v;
  for (const auto& [k, v] : m.timings) t[k] = v;
  j["timings"] = t;
  j["scene"] = info.scene_json.empty() ? ordered_json() : ordered_json::parse(info.scene_json);
  return j.dump(2) + "\n";
}

void write_measurement_files(const std::filesystem::path& dir, const analysis::Measurements& m, const RunInfo& info) {
  common::write_file(dir / "stats.json", stats_json(m, info));

  std::string profile = "z_lo,z_hi,porosity\n";
  for (const auto& b : m.profile) profile += fmt::format("{},{},{}\n", b.z_lo, b.z_hi, b.porosity);
  common::write_file(dir / "porosity_profile.csv", profile);

  std::string classes = "r_lo,r_hi,spheres,mean";
  const std::size_t width = m.coordination.histogram.size();
  for (std::size_t k = 0; k < width; ++k) classes += fmt::format(",n{}", k);
  classes += "\n";
  auto row = [&](double lo, double hi, std::uint64_t n, double mean, const std::vector<std::uint64_t>& h) {
    classes += fmt::format("{},{},{},{}", lo, hi, n, mean);
    for (std::size_t k = 0; k < width; ++k) classes += fmt::format(",{}", k < h.size() ? h[k] : 0);
    classes += "\n";
  };
  for (const auto& rc : m.coordination.by_radius) row(rc.r_lo, rc.r_hi, rc.spheres, rc.mean, rc.histogram);
  common::write_file(dir / "coordination_by_radius.csv", classes);

  if (const auto& rc = m.radius_correlation) {
    const auto* init = info.correlation && info.correlation->initial ? &*info.correlation->initial : nullptr;
    std::string text = "lag_over_mean_diameter";
    for (const char* axis : kAxisNames) text += fmt::format(",along_{0},pairs_{0}", axis);
    if (init)
      for (const char* axis : kAxisNames) text += fmt::format(",initial_along_{0},initial_pairs_{0}", axis);
    text += "\n";
    for (std::size_t k = 0; k < rc->lag.size(); ++k) {
      text += fmt::format("{}", rc->lag[k]);
      for (std::size_t a = 0; a < 3; ++a) text += fmt::format(",{},{}", rc->along[a][k], rc->pairs[a][k]);
      if (init && k < init->lag.size())
        for (std::size_t a = 0; a < 3; ++a) text += fmt::format(",{},{}", init->along[a][k], init->pairs[a][k]);
      text += "\n";
    }
    common::write_file(dir / "radius_correlation.csv", text);
  }
  if (m.rdf) {
    std::string rdf = "r_over_mean_diameter,g,pairs\n";
    for (std::size_t k = 0; k < m.rdf->r.size(); ++k) rdf += fmt::format("{},{},{}\n", m.rdf->r[k], m.rdf->g[k], m.rdf->pairs[k]);
    common::write_file(dir / "rdf.csv", rdf);
  }
}

}  // namespace porepack::io
