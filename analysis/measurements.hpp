#pragma once
// All measurements of Sec. IV on one packing, with the settings of the scene's [analysis] section.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/contacts.hpp"
#include "analysis/porosity.hpp"
#include "analysis/radius_correlation.hpp"
#include "analysis/rdf.hpp"
#include "packer/packing.hpp"

namespace porepack::analysis {

/// The most slabs the porosity profile may have (tens of bytes a slab, and a row of porosity_profile.csv): a
/// profile_bin that would give more is a common::SettingError naming [analysis] profile_bin. `porepack pack` refuses
/// such a scene before the rearrangement, from the placement (pipeline/pack_stage.cpp).
inline constexpr double kMaxProfileSlabs = 1e7;

/// The scene's [analysis] section. Lengths in units of the mean diameter D (number mean of 2 r_i).
struct AnalysisSpec {
  double margin = 3.0;              ///< D excluded above the floor and below the top for bulk measures
  bool rdf = true;                  ///< compute g(r)
  double rdf_max = 5.0;             ///< largest r of g(r), in D
  double rdf_bin = 0.02;            ///< bin width of g(r), in D
  double rdf_error = 0.01;          ///< relative error of g aimed at, at one D (Rdf; 0: every centre a reference)
  std::uint64_t seed = 1;           ///< seed of the analysis's random stream (the scene's [packing] seed)
  double profile_bin = 0.1;         ///< slab thickness of the porosity profile, in D
  double contact_tolerance = 1e-6;  ///< relative gap that still counts as contact
  std::vector<double> radius_class_edges;  ///< m; empty: default_radius_class_edges
  double correlation_max_lag = 0;   ///< m; > 0: measure the correlation of ln r up to this lag
  std::array<double, 3> correlation_fit_range{};  ///< m: lags its exponential fits along x, y and z reach
  std::array<double, 3> correlation_lengths{};    ///< m: l_cx, l_cy, l_cz of the field, for its reference curve
};

/// What `measure` found. All lengths in metres unless named otherwise.
struct Measurements {
  std::uint64_t count = 0;
  double mean_diameter = 0;         ///< D, number mean of 2 r_i
  double sauter_diameter = 0;       ///< d_32 = 2 sum r^3 / sum r^2
  double median_radius = 0;         ///< r_o used for the default radius classes
  double top = 0;                   ///< max over spheres of z_i + r_i
  double porosity = 0;              ///< porosity of the bulk window
  double porosity_whole = 0;        ///< porosity of [0, top]
  Interior interior;                ///< the bulk window, how it was found, and the loose top layer above it (analysis/porosity.hpp)
  /// The bulk window: the stationary interior within [margin D, top - margin D] (bulk_window).
  const Slab& window() const { return interior.window; }
  std::vector<ProfileBin> profile;  ///< porosity against z
  Contacts contacts;
  Coordination coordination;
  std::uint64_t floor_contacts = 0;
  std::optional<Rdf> rdf;
  std::optional<RadiusCorrelation> radius_correlation;  ///< measured on the stationary interior
  std::optional<FieldReference> radius_correlation_reference;  ///< what the field itself would give there
  std::map<std::string, double> timings;  ///< seconds per stage
};

/// Measures a packing. A bulk window that is empty (the packing is thinner than two margins) is a common::SettingError
/// naming [analysis] margin; the message says how thick it is and what margin would fit.
Measurements measure(const packer::Packing& packing, const AnalysisSpec& spec, double median_radius);

}  // namespace porepack::analysis
