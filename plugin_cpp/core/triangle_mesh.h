// Triangle meshes for the denoising family: input checks, edge topology and basic geometry.
//
// Conventions (libigl style): V is #V by 3 (double, row-major), F is #F by 3 (int, row-major),
// each row of F lists a triangle's vertices counter-clockwise (seen from outside). Local edge k
// of a face is the edge opposite its local vertex k, i.e. F(f,(k+1)%3) -> F(f,(k+2)%3).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "common.h"
#include "graph.h"

namespace mf {

/// Per-face (or per-line) 3-vector fields: #F by 3, row-major so a row is one vector.
using Field3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatrixX3iRow = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Edge topology of a manifold, consistently oriented triangle mesh.
struct MeshTopology {
  int num_vertices = 0;
  int num_faces = 0;
  int num_edges = 0;
  /// #E by 2, edge e runs from edges(e,0) to edges(e,1) with edges(e,0) < edges(e,1): the fixed
  /// edge orientation of the paper's sgn(e, tau).
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> edges;
  /// #E by 2: the faces on each edge; edge_faces(e,1) = -1 on a boundary edge.
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> edge_faces;
  /// #F by 3: edge id of local edge k (opposite local vertex k).
  MatrixX3iRow face_edges;
  /// #F by 3: sgn(e, tau) of local edge k, +1 if the face runs along the edge's orientation.
  MatrixX3iRow face_edge_sign;
  /// #F by 3: the face across local edge k, -1 on the boundary.
  MatrixX3iRow face_neighbors;
  /// #V: number of faces around each vertex (0 for an isolated vertex).
  std::vector<int> vertex_valence;
  bool is_boundary_edge(int e) const { return edge_faces(e, 1) < 0; }
};

/// Checks a triangle mesh and builds its topology. Throws std::invalid_argument, naming the
/// problem and its first offending element, for: no vertices or no faces, V not #V by 3,
/// NaN/infinite coordinates, indices out of range, a face repeating a vertex, an edge shared by
/// more than two faces (non-manifold), two faces running along a shared edge in the same
/// direction (inconsistent orientation), and zero-area faces (twice the area at most 1e-12 times
/// the sum of the squared edge lengths, when `reject_degenerate`). Isolated vertices are allowed:
/// every algorithm of the family leaves them where they are.
/// `who` prefixes the messages (e.g. "high-order normal filtering"); `face_ids`, when given,
/// is how the messages number the faces (#F: the input face of each row of F).
MeshTopology mesh_topology(const MatrixXdR& V, const MatrixX3iR& F, const std::string& who,
                           bool reject_degenerate = true, const std::vector<int>* face_ids = nullptr);

/// The checks of mesh_topology that no working mesh (working_mesh.h) can mend: vertices and
/// faces present, V #V by 3 and finite, indices in range. Throws std::invalid_argument.
void check_mesh_input(const MatrixXdR& V, const MatrixX3iR& F, const std::string& who);

/// Whether face f repeats a vertex or has zero area (twice its area at most 1e-12 times the sum
/// of its squared edge lengths).
bool is_degenerate_face(const MatrixXdR& V, const MatrixX3iR& F, Eigen::Index f);

/// Unit face normals, #F by 3 ((v1-v0) x (v2-v0) normalised; a zero row for a zero-area face).
Field3 face_normals(const MatrixXdR& V, const MatrixX3iR& F);
/// Face areas, #F.
Eigen::VectorXd face_areas(const MatrixXdR& V, const MatrixX3iR& F);
/// The positions 0 .. #keys - 1 in the order of (key, position): the order std::sort gives with
/// that comparator, for keys `smaller vertex << 32 | larger vertex`. A counting sort on the
/// high half, then each bucket (one vertex's edges, a few) by key: linear where std::sort on
/// 3 #F half-edges was the largest serial step of a denoiser's set-up (rabbit: 5 % of bilateral).
std::vector<uint32_t> order_by_edge_key(const std::vector<uint64_t>& keys);
/// Mean length of the distinct undirected edges of F (1 if F has no edge of positive length).
double mean_edge_length(const MatrixXdR& V, const MatrixX3iR& F);
/// rescale_exponent (common.h) of the coordinates V: 0 unless they are near 1e-160 or 1e200.
int coordinate_rescale_exponent(const MatrixXdR& V);
/// X times 2^e, element by element with std::ldexp: exact (no subnormal factor like 2^-1024).
MatrixXdR times_pow2(const MatrixXdR& X, int e);
/// run(V), or, for coordinates near 1e-160 or 1e200, run on the exact rescaling V 2^-e with
/// unscale(result, e) mapping its lengths and positions back (e = coordinate_rescale_exponent):
/// the one place where every filter's power-of-two rescaling happens.
template <class Run, class Unscale>
auto on_rescaled(const MatrixXdR& V, Run&& run, Unscale&& unscale) {
  const int e = coordinate_rescale_exponent(V);
  if (e == 0) return run(V);
  auto r = run(times_pow2(V, -e));
  unscale(r, e);
  return r;
}

/// The coordinates every denoiser of the family works in: (V - c) / h, c the mean of the
/// vertices that faces use, h = mean_edge_length(V, F). Parameters are then dimensionless and
/// results depend neither on the mesh's scale and position nor on isolated vertices.
MatrixXdR normalised_vertices(const MatrixXdR& V, const MatrixX3iR& F, double* h,
                              Eigen::RowVector3d* centre = nullptr);

}  // namespace mf
