// Error metrics of mesh denoising (Liu, Lai, Zhang, Wu, Section 6; Sun et al. 2007).
#pragma once

#include <Eigen/Core>

#include "graph.h"
#include "triangle_mesh.h"

namespace mf {

/// MSAE: mean over faces of the squared angle (radians^2) between the normals of (V, F) and of
/// (Vref, F) (same connectivity, V and Vref #V by 3, F #F by 3). Zero-area faces count as angle 0
/// when both are degenerate and as pi/2 when one is.
double msae(const MatrixXdR& V, const MatrixXdR& Vref, const MatrixX3iR& F);
/// The same from two normal fields (#F by 3 each).
double msae(const Field3& N, const Field3& Nref);

/// E_v,2 = sqrt( sum_i A_i dist(v_i, M_ref)^2 / (3 sum_tau s_tau) ), A_i the area of the faces of
/// (V, F) around v_i, s_tau the face areas of (V, F), dist the exact distance to the nearest
/// triangle of the reference mesh (Vref, Fref); the connectivities may differ.
double ev2(const MatrixXdR& V, const MatrixX3iR& F, const MatrixXdR& Vref, const MatrixX3iR& Fref);

/// The mesh diff's per-face normal angles, degrees: atan2(|n x m|, n . m) of the unnormalised
/// normals n of (V, F) and m of (Vref, F), for the faces where neither is zero (the others left
/// out, so the result may be shorter than F). F's indices must be valid in both.
Eigen::VectorXd face_normal_angles_deg(const Eigen::Ref<const MatrixXdR>& V, const Eigen::Ref<const MatrixXdR>& Vref,
                                       const MatrixX3iR& F);

/// The mesh diff's topology counts of the faces F (#F by 3) over nv vertices, for any mesh
/// (non-manifold, repeated vertices: an edge (u, u) is an edge too): edges used by one face
/// (boundary), by more than two (non-manifold), connected components of the faces, and of the
/// boundary edges (loops).
struct TopologyCounts {
  int boundary_loops = 0, components = 0, non_manifold_edges = 0;
  bool closed = false;  ///< no boundary and no non-manifold edge
};
TopologyCounts topology_counts(const MatrixX3iR& F, Eigen::Index nv);

/// D_global = min face area / max face area.
double d_global(const MatrixXdR& V, const MatrixX3iR& F);
/// D_local = min over faces of (shortest edge / longest edge).
double d_local(const MatrixXdR& V, const MatrixX3iR& F);

struct DenoisingError {
  double msae = -1;        ///< radians^2; -1 if the connectivities differ
  double ev2 = 0;          ///< absolute length
  double ev2_relative = 0; ///< ev2 / mean edge length of the reference
  double mean_angle_deg = -1;  ///< mean angle between normals in degrees; -1 if F differ
  int foldovers = -1;      ///< faces turned by more than 90 degrees from the reference; -1 if F differ
  double d_global = 0, d_local = 0;  ///< triangle quality of (V, F)
};

/// All metrics of (V, F) against the reference (Vref, Fref). Throws std::invalid_argument on
/// empty or invalid input.
DenoisingError denoising_error(const MatrixXdR& V, const MatrixX3iR& F, const MatrixXdR& Vref, const MatrixX3iR& Fref);

}  // namespace mf
