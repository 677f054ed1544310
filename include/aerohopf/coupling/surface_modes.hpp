#pragma once
// Surface displacement fields (per unit modal coordinate) that drive MeshMotion: a wing's
// structural modes carried to the fluid surface by the CVT, and the rigid plunge and pitch of a
// section for the pitch-plunge aerofoil.
#include "aerohopf/coupling/mesh_motion.hpp"
#include "aerohopf/structure/modal_model.hpp"

namespace aerohopf::coupling {

/// A ModeSet with points and shapes divided by the grid unit L (metres), so shapes are grid
/// units per unit q; frequencies and generalized masses are unchanged.
structure::ModeSet to_grid_units(structure::ModeSet modes, double L_m);

/// The modes of `nd_modes` (grid units, on a structured structural grid) at surface points by
/// the CVT (CvtTransfer, linearised: dx_a = S phi). Points beyond the wing tip (y > y_tip, the
/// sheet) take the displacement of their projection (x, y_tip, z) on the tip plane, faded by
/// tfi_blend((y - y_tip) / (y_far - y_tip)) to zero at the spanwise far field y_far. The map is a
/// function of position alone, so points shared by blocks move together.
SurfaceModes wing_surface_modes(const structure::ModeSet& nd_modes, double y_tip, double y_far);

/// Rigid section motion, linearised: mode 0 is plunge xi = h / b, positive down, displacement
/// (0, 0, -b) per unit xi; mode 1 is pitch alpha, nose up, about the elastic axis (x_ea, z = 0):
/// (z, 0, -(x - x_ea)) per radian. Lengths in grid units.
SurfaceModes pitch_plunge_surface_modes(double semichord, double x_elastic_axis);

}  // namespace aerohopf::coupling
