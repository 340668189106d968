// Difference operators on piecewise-constant face fields (Liu, Lai, Zhang, Wu, Section 3).
//
// Spaces: V_M = R^#F (one value per face, inner product (4) weighted by the face areas s),
// Q_M = R^#E (one value per edge, inner product (7) weighted by the edge lengths len(e)),
// P_M = R^(3 #F) (one value per line l from a face's barycenter to one of its vertices, the line
// of face f and local vertex j having index 3 f + j; inner product (12) weighted by len(l)).
// Multi-channel fields are stored one channel per column (e.g. normals: #F by 3) and every
// operator acts channel by channel.
//
// Line l = (f, j): its two edges e+ and e- are the local edges of f that contain vertex j (local
// edges (j+1)%3 and (j+2)%3), tau+ and tau- the faces across them. (10): [[u]]_l = u_{tau+} +
// u_{tau-} - 2 u_tau when both e+ and e- are interior, 0 when either lies on the boundary.
// A line is "active" when both its edges are interior.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "triangle_mesh.h"

namespace mf {

using SparseMatrixR = Eigen::SparseMatrix<double, Eigen::RowMajor>;

struct FaceOperators {
  MeshTopology topo;
  Eigen::VectorXd area;         ///< #F: s_tau
  Eigen::VectorXd edge_length;  ///< #E: len(e)
  Eigen::VectorXd line_length;  ///< 3#F: len(l), l = 3 f + j from the barycenter of f to F(f,j)
  std::vector<char> line_active;  ///< 3#F: both edges of the line are interior
  SparseMatrixR grad;           ///< #E by #F: (5)-(6), [u]_e = sum_{tau > e} u_tau sgn(e,tau), 0 on the boundary
  SparseMatrixR div;            ///< #F by #E: (8), the adjoint of -grad
  SparseMatrixR grad2;          ///< 3#F by #F: (9)-(11) with the Neumann rule (10)
  SparseMatrixR grad2_adjoint;  ///< #F by 3#F: (13), assembled from its own formula (not a transpose)
  SparseMatrixR laplacian;      ///< #F by #F: (18), equals div * grad
  // The matrices not asked of face_operators() stay empty (0 by 0).

  int num_faces() const { return topo.num_faces; }
  int num_edges() const { return topo.num_edges; }
  int num_lines() const { return 3 * topo.num_faces; }
};

/// Which matrices face_operators() builds (a bit set). A normal filter needs one or two of the
/// five: the others would be a fifth of w-HO's peak memory on the dragon, unused.
enum FaceOperatorSet : unsigned {
  kGrad = 1,
  kDiv = 2,
  kGrad2 = 4,
  kGrad2Adjoint = 8,
  kLaplacian = 16,
  kAllFaceOperators = 31,
};

/// Builds the operators of Section 3 once for the mesh (V #V by 3, F #F by 3): the areas and
/// lengths always, the matrices in `which`. Checks the mesh with mesh_topology() (throws
/// std::invalid_argument on bad input; see triangle_mesh.h). Boundaries and several connected
/// components are handled (components do not interact).
FaceOperators face_operators(const MatrixXdR& V, const MatrixX3iR& F, unsigned which = kAllFaceOperators);
/// The same from the mesh's topology, already built (and so checked) by mesh_topology(V, F, ...).
FaceOperators face_operators(const MatrixXdR& V, const MatrixX3iR& F, MeshTopology topo,
                             unsigned which = kAllFaceOperators);

/// Inner product (4) of two face fields (#F by c): sum_tau s_tau sum_c a(tau,c) b(tau,c).
double inner_faces(const FaceOperators& op, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
/// Inner product (7) of two edge fields (#E by c), weighted by len(e).
double inner_edges(const FaceOperators& op, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);
/// Inner product (12) of two line fields (3#F by c), weighted by len(l).
double inner_lines(const FaceOperators& op, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace mf
