// Turning back target normals that fold the surface, before a vertex update follows them.
//
// A face normal that points against the area-weighted sum of the normals around its three
// vertices (more than 90 degrees from it) is a fold of the normal field, not a feature: on an
// oriented surface the faces around a face's corners are mostly on its own side, even on a blade's
// crest or at a corner where three planes meet (there the other planes' normals add nothing
// along it). Normal filters keep such faces where the noise turned them over (an l1 penalty and
// the dynamic weights take the flip for an edge to preserve), and the folding-free update then
// follows them faithfully. Each round replaces every such normal by that sum, from the previous
// round's normals (so the result does not depend on the order or the thread count), until none
// is left or `max_rounds` have run: a larger flipped group is eaten from its rim inwards.
#pragma once

#include <Eigen/Core>

#include "triangle_mesh.h"  // Field3
#include "vertex_corners.h"

namespace mf {

/// A normal whose cosine with the sum around it is below this (90 degrees) is a fold.
/// 104.5 degrees (cosine -0.25) until rule revision 5: chosen when unfolding was measured always
/// on, where 90 degrees made the paper's Table 2 worse (block, part-lp); the automatic rule runs
/// it only from a noise level of 0.13 (0.1 since revision 6), and there 90 degrees was better on
/// the 44 benchmark cases (docs/denoising.md: 13 better, 4 worse, half the faces against their
/// neighbours).
constexpr double kFoldCos = 0.0;
/// Rounds of unfold_normals at most.
constexpr int kUnfoldRounds = 20;

/// Unfolds N (#F by 3, unit rows) in place, against the faces around each face's vertices
/// (`around`, of F), weighted by `area` (#F). Returns the number of faces whose normal it
/// replaced (each counted once).
int unfold_normals(Field3& N, const MatrixX3iR& F, const VertexCorners& around, const Eigen::VectorXd& area,
                   int max_rounds, int threads);

}  // namespace mf
