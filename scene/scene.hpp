#pragma once
// A scene: the TOML file that says what the user wants porepack to build and measure.
//
// Parsing is strict: an unknown section or key, a wrong type or a value out of range is a
// common::InputError that names the file, line and key, quotes the value and says what is allowed.
// Keys, their defaults, ranges and units are the table of scene/keys.hpp (printed in docs/scene-reference.md).
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/measurements.hpp"
#include "packer/initial_placement.hpp"
#include "packer/lattice.hpp"
#include "packer/rearrangement.hpp"
#include "packer/size_distribution.hpp"
#include "scene/keys.hpp"

namespace porepack::scene {

/// The choices of the scene's string keys, in the order of their row's choices in the key table (scene/keys.cpp).
enum class Distribution { lognormal, uniform, table };
enum class TableBasis { mass, number };
enum class Preset { rcp, rlp };
enum class CorrelationModel { exponential };
enum class Contacts { exact, shrink, enlarge, bridge };
enum class StlFormat { binary, ascii };
enum class ZFaces { periodic, mirror };
enum class Accuracy { draft, standard, fine };
enum class Axis { x, y, z };

/// The key whose choices an enum's values are.
template <class E>
struct ChoiceKey;
template <> struct ChoiceKey<Distribution> { static constexpr const char* section = "sizes"; static constexpr const char* key = "distribution"; };
template <> struct ChoiceKey<TableBasis> { static constexpr const char* section = "sizes"; static constexpr const char* key = "table_basis"; };
template <> struct ChoiceKey<Preset> { static constexpr const char* section = "packing"; static constexpr const char* key = "preset"; };
template <> struct ChoiceKey<packer::LatticeKind> { static constexpr const char* section = "packing"; static constexpr const char* key = "lattice"; };
template <> struct ChoiceKey<CorrelationModel> { static constexpr const char* section = "correlation"; static constexpr const char* key = "model"; };
template <> struct ChoiceKey<packer::CorrelatedPlacement> { static constexpr const char* section = "correlation"; static constexpr const char* key = "placement"; };
template <> struct ChoiceKey<Contacts> { static constexpr const char* section = "mesh"; static constexpr const char* key = "contacts"; };
template <> struct ChoiceKey<ZFaces> { static constexpr const char* section = "mesh"; static constexpr const char* key = "z_faces"; };
template <> struct ChoiceKey<StlFormat> { static constexpr const char* section = "mesh"; static constexpr const char* key = "stl"; };
template <> struct ChoiceKey<Accuracy> { static constexpr const char* section = "flow"; static constexpr const char* key = "accuracy"; };
template <> struct ChoiceKey<Axis> { static constexpr const char* section = "flow"; static constexpr const char* key = "direction"; };

/// The name a scene gives a choice: "lognormal", "draft", "x".
template <class E>
const std::string& name_of(E value) {
  return key_spec(ChoiceKey<E>::section, ChoiceKey<E>::key).choices.at(static_cast<std::size_t>(value));
}

// The sections as parsed. Every field is set by parse_scene; the defaults of the keys left out are the key table's
// (scene/keys.cpp), not these initialisers.

/// [domain]: the periodic box of Sec. III.A.
struct DomainSection {
  double size_x = 0, size_y = 0;  ///< size = [X, Y] (m), lateral period, periodic in x and y
  std::optional<double> height;   ///< height = Z (m), initial depth; else it follows from [packing] count (a lattice: its period)
};

/// [sizes]: the particle-size distribution.
struct SizesSection {
  Distribution distribution{};            ///< lognormal (Eq. 3.1), uniform or table
  std::optional<double> median_radius;     ///< r_o (m), lognormal and uniform
  double sigma = 0;                        ///< sigma, std of ln r (lognormal)
  double truncation = 0;                   ///< probability cut from each tail (lognormal)
  std::vector<std::pair<double, double>> table;  ///< [[d (m), cumulative fraction], ...] (table)
  TableBasis table_basis{};                ///< mass (sieve curve) or number (table)
};

/// [packing]: placement (Eq. 3.3) and the rearrangement controls of Sec. III.B.
struct PackingSection {
  std::optional<Preset> preset;        ///< rcp or rlp: sets initial_porosity, stable_sites, porosity_index
  std::optional<double> target_porosity;  ///< bulk porosity wanted: porosity_index is calibrated on pilot packings
  std::uint64_t pilot_count = 0;       ///< spheres in each pilot packing
  std::optional<std::uint64_t> count;  ///< N; else spheres are added until Eq. 3.3 holds
  double initial_porosity = 0;         ///< phi_0 (Eq. 3.3)
  int porosity_index = 0;              ///< I, 1 <= I <= N_s
  int stable_sites = 0;                ///< N_s
  int max_moves = 0;                   ///< N_m
  std::uint64_t seed = 0;              ///< seed of every random stream
  bool rearrange = false;              ///< false: stop after the initial placement
  double max_step = 0;                 ///< O_t,m in units of r_o
  double small_radius = 0;             ///< r_c in units of r_o
  bool bridging = false;               ///< register bridged spheres
  int kicks_before_shrink = 0;         ///< kicks before a sphere counts as locked in
  double shrink = 0;                   ///< radius fraction lost per shrink
  double site_spread = 0;              ///< offsets of the starting points of sites 2..N_s, in d_c
  int threads = 0;                     ///< threads of the rearrangement, 0: all the machine has (speed only: the same packing)
  std::optional<packer::LatticeKind> lattice;  ///< sc, bcc or fcc: a regular lattice instead of a random packing
  double solid_fraction = 0;           ///< c of the lattice (1 - porosity)
  std::array<int, 3> lattice_cells{1, 1, 1};  ///< unit cells along x, y, z
};

/// Default [mesh] snap_iterations (snappyHexMesh's nFeatureSnapIter): 3 for a packing, 10 for a lattice, whose
/// presets were measured against Zick & Homsy with 10 (docs/accuracy-cost.md, "Snapping iterations").
inline constexpr int kPackingSnapIterations = 3;
inline constexpr int kLatticeSnapIterations = 10;

/// [mesh]: the sample box and the surfaces snappyHexMesh meshes (docs/meshing.md).
struct MeshSection {
  std::optional<std::pair<double, double>> box_z;  ///< [z0, z1] (m); default: centred in the bulk window
  std::optional<std::array<double, 2>> box_xy;  ///< lateral origin [x0, y0] (m); default: the clearest (meshing/sample_box.hpp)
  ZFaces z_faces{};                    ///< the box's top and bottom: periodic (the z tiling) or mirror (symmetry planes)
  double cells_per_diameter = 0;       ///< surface cells per mean diameter; default from [flow] accuracy
  int refinement = 0;                  ///< snappy surface refinement level
  Contacts contacts{};                 ///< exact, shrink, enlarge, bridge
  double contact_change = 0;           ///< radius fraction (shrink, enlarge) or bridge radius / smaller radius
  double facet_size = 0;               ///< triangle edges in surface cells
  int snap_iterations = 0;             ///< snappyHexMesh's snapping iterations (nFeatureSnapIter)
  StlFormat stl{};                     ///< binary or ascii
};

/// [flow]: the OpenFOAM permeability run (docs/flow.md).
struct FlowSection {
  Accuracy accuracy{};                 ///< draft, standard, fine: mesh resolution and solver tolerance
  Axis direction{};                    ///< mean flow along x, y or z
  bool tensor = false;                 ///< true: three runs (x, y, z) and the full permeability tensor
  double viscosity = 0;                ///< mu (Pa s), dynamic viscosity
  double density = 0;                  ///< rho (kg/m^3)
  std::optional<double> reynolds;      ///< Re = rho U_s D / mu; absent: creeping (Stokes) flow
  double tolerance = 0;                ///< initial residual of p and U at which SIMPLE stops; default from accuracy
  int max_iterations = 0;              ///< SIMPLE iterations at most; default from accuracy
  bool extrapolate = false;            ///< also solve on a mesh half as fine and Richardson-extrapolate k
  int extrapolation_order = 0;         ///< p of the error C h^p assumed: 2 for a lattice, 1 for a random packing (default)
  int samples = 0;                     ///< K disjoint boxes of the packing, meshed and solved each: k of the medium and its standard error
};

/// [correlation]: spatially correlated radii (Sec. III.A, Eq. 3.2). Absent: uncorrelated, no field.
struct CorrelationSection {
  CorrelationModel model{};               ///< Eq. 3.2, C(h) = exp(-|h / l_c|)
  packer::CorrelatedPlacement placement{};  ///< how radii and centres follow the field (packer/initial_placement.hpp)
  double length_x = 0, length_y = 0, length_z = 0;  ///< lengths = [l_cx, l_cy, l_cz] (m)
  std::optional<double> grid_spacing;      ///< node spacing (m); default the median diameter 2 r_o
  std::optional<double> vertical_scale;    ///< even_solid: the field's z over the placement's; absent: from a pilot
  std::optional<std::uint64_t> seed;       ///< the field's own seed; default [packing] seed
};

/// One section of a scene and its keys, in the order docs/scene-reference.md lists them.
struct SectionKeys {
  std::string section;            ///< "domain", "sizes", ...
  std::vector<std::string> keys;  ///< every key the section accepts
};
/// Every section and key a scene may have (key_specs(), by section): the parser accepts these and no other, the
/// resolved echo writes no other. The top level has `description` only.
const std::vector<SectionKeys>& known_keys();

/// A parsed, validated scene with every default filled in.
struct Scene {
  std::string source;                  ///< where it came from (file path), for messages
  std::vector<std::string> overrides;  ///< the --set expressions applied, in order
  std::string description;
  DomainSection domain;
  SizesSection sizes;
  PackingSection packing;
  analysis::AnalysisSpec analysis;
  std::optional<CorrelationSection> correlation;
  MeshSection mesh;
  FlowSection flow;
  bool has_flow = false;               ///< the scene has a [mesh] or [flow] section: it asks for permeability
  bool flow_section = false;           ///< the scene has a [flow] section: porepack run solves (else [mesh] alone: surfaces)

  /// True for a regular lattice ([packing] lattice): no random packing is made.
  bool is_lattice() const { return packing.lattice.has_value(); }

  /// The size distribution the scene describes.
  packer::SizeDistribution size_distribution() const;
  /// The placement parameters the scene describes.
  packer::PlacementSpec placement() const;
  /// The correlated field the scene describes, if it has a [correlation] section.
  std::optional<packer::Correlation> correlated_radii() const;
  /// The rearrangement parameters the scene describes (lengths made absolute with r_o).
  packer::RearrangementSpec rearrangement() const;
};

/// Parses scene text. `source` names it in messages; `overrides` are "section.key=value" expressions
/// (the value is TOML; a bare word is taken as a string) applied before validation.
Scene parse_scene(const std::string& text, const std::string& source, const std::vector<std::string>& overrides = {});

/// Reads and parses a scene file; a missing or unreadable file is an InputError.
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

/// The resolved scene as TOML: every key with its value, defaults filled in, overrides applied, so
/// that parsing it gives the same scene. `notes` become comment lines under the header.
std::string to_toml(const Scene& scene, const std::vector<std::string>& notes = {});

/// The resolved scene as JSON text (same content as to_toml), for embedding in stats.json.
std::string to_json(const Scene& scene);

/// Whether two scene texts (to_toml's, as echoed into an output) give the same keys and values, comments aside,
/// with the sections named in `leave_out` ("mesh", "flow": those that do not change a packing) left out. A text
/// that is not TOML is the same as no other.
bool same_scene_text(const std::string& a, const std::string& b, const std::vector<std::string>& leave_out = {});

}  // namespace porepack::scene
