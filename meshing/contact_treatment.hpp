#pragma once
// What to do where spheres touch, and the solid volume each choice adds or removes.
//
// snappyHexMesh meshes exact contacts (it fills each one over about a cell), and every way of
// avoiding them changes the solid and with it the permeability (docs/meshing.md has the measurements).
// The treatments here exist to be measured against "exact"; the default is "exact".
#include <string>
#include <vector>

#include "meshing/sample_box.hpp"

namespace porepack::meshing {

enum class ContactTreatment {
  exact,    ///< spheres as packed
  shrink,   ///< every radius times (1 - change): contacts open into gaps
  enlarge,  ///< every radius times (1 + change): contacts become overlaps
  bridge,   ///< a solid cylinder of radius change * min(r_i, r_j) along every contact
};
ContactTreatment contact_treatment_from(const std::string& name);  ///< "exact", "shrink", "enlarge", "bridge"
std::string to_string(ContactTreatment t);

/// A bridge between two touching spheres, from centre `a` to centre `b` (m).
struct Bridge {
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();
  double radius = 0;  ///< m
  std::array<int, 3> shift{0, 0, 0};  ///< periods added (0, 0, 0: in the tile)
};

/// The periodic tile after a treatment.
struct TreatedTile {
  std::vector<PlacedSphere> spheres;  ///< the tile's spheres, radii changed by the treatment
  std::vector<Bridge> bridges;        ///< in tile coordinates (a inside the tile)
  std::size_t contacts = 0;           ///< pairs with gap <= tolerance (r_i + r_j), as packed
  double solid_volume_packed = 0;     ///< m^3 of solid in one period of the box (between its mirror faces), as packed
  double solid_volume_treated = 0;    ///< the same after the treatment
};

/// Applies `treatment` to the tile. `change` is the radius fraction (shrink, enlarge) or the bridge
/// radius over the smaller sphere's (bridge); `tolerance` the relative gap counted as contact.
/// Solid volumes are exact for pairwise overlaps (sphere volumes minus lenses, plus the part of each
/// bridge outside its two spheres); a point inside three spheres at once is counted twice. Between
/// mirror faces (box.z_periodic false) the spheres are cut by the faces, and a lens or bridge counts
/// where the middle of its pair lies.
TreatedTile treat_contacts(const std::vector<PlacedSphere>& tile, const Box& box, ContactTreatment treatment, double change,
                           double tolerance);

/// Volume (m^3) of the lens where spheres of radii r1, r2 at distance d overlap (0 if they do not).
double lens_volume(double r1, double r2, double d);

/// Every image (shifts -1..1) of the tile's bridges whose bounding box meets the box.
std::vector<Bridge> bridge_images_meeting_box(const std::vector<Bridge>& bridges, const Box& box);

}  // namespace porepack::meshing
