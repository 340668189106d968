#include "working_mesh.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace mf {
namespace {

// vertex_of for exact duplicates among the vertices faces use: the smallest index per position.
std::vector<int> weld_duplicates(const MatrixXdR& V, const MatrixX3iR& F, int* welded) {
  const int nv = static_cast<int>(V.rows());
  std::vector<int> of(nv);
  std::iota(of.begin(), of.end(), 0);
  std::vector<char> used(nv, 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[F(f, k)] = 1;
  std::vector<int> order;
  order.reserve(nv);
  for (int v = 0; v < nv; ++v)
    if (used[v]) order.push_back(v);
  auto less = [&](int a, int b) {
    for (int j = 0; j < 3; ++j)
      if (V(a, j) != V(b, j)) return V(a, j) < V(b, j);
    return a < b;
  };
  std::sort(order.begin(), order.end(), less);  // V is finite: a strict weak order
  *welded = 0;
  for (size_t i = 1; i < order.size(); ++i) {
    const int a = order[i - 1], b = order[i];
    if (V.row(a) == V.row(b)) of[b] = of[a], ++*welded;  // a is the smallest of its run
  }
  return of;
}

// The kept faces of F on the indices `of`: those not degenerate after welding.
void keep_faces(const MatrixXdR& V, const MatrixX3iR& F, const std::vector<int>& of, WorkingMesh& w) {
  w.face_of.clear();
  MatrixX3iR G(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) G(static_cast<Eigen::Index>(w.face_of.size()), k) = of[F(f, k)];
    if (!is_degenerate_face(V, G, static_cast<Eigen::Index>(w.face_of.size())))
      w.face_of.push_back(static_cast<int>(f));
  }
  G.conservativeResize(static_cast<Eigen::Index>(w.face_of.size()), 3);
  w.F = std::move(G);
  w.dropped = static_cast<int>(F.rows() - w.F.rows());
}

}  // namespace

WorkingMesh working_mesh(const MatrixXdR& V, const MatrixX3iR& F, const std::string& who) {
  check_mesh_input(V, F, who);
  WorkingMesh w;
  w.vertex_of = weld_duplicates(V, F, &w.welded);
  bool any_degenerate = false;
  for (Eigen::Index f = 0; f < F.rows() && !any_degenerate; ++f) any_degenerate = is_degenerate_face(V, F, f);
  if (w.welded == 0 && !any_degenerate) {
    w.identity = true;
    return w;
  }
  w.identity = false;
  keep_faces(V, F, w.vertex_of, w);
  bool checked = false;
  if (w.welded > 0) {
    try {
      mesh_topology(V, w.F, who);
      checked = true;
    } catch (const std::invalid_argument&) {
      // Welding joined sheets that only touch: keep the vertices apart, leave out degenerate faces.
      std::iota(w.vertex_of.begin(), w.vertex_of.end(), 0);
      w.welded = 0;
      keep_faces(V, F, w.vertex_of, w);
      if (w.dropped == 0) return WorkingMesh{true, {}, {}, w.vertex_of, 0, 0};  // nothing to mend
    }
  }
  require(w.F.rows() > 0, who + ": every face is degenerate (zero area or a repeated vertex); nothing to filter");
  // What the filters will find wrong with the kept faces, said in the input's face numbers and
  // with what was left out (a fan of three faces on an edge, one of zero area, leaves two faces
  // that may run the same way).
  if (!checked) try {
      mesh_topology(V, w.F, who, true, &w.face_of);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(e.what()) + " (once the " + std::to_string(w.dropped) +
                                  " degenerate face(s), of zero area or with a repeated vertex, were left out)");
    }
  return w;
}

MatrixXdR input_vertices(const WorkingMesh& w, const MatrixXdR& Vw) {
  if (w.identity) return Vw;
  MatrixXdR V(Vw.rows(), Vw.cols());
  for (Eigen::Index v = 0; v < Vw.rows(); ++v) V.row(v) = Vw.row(w.vertex_of[v]);
  return V;
}

Field3 input_face_normals(const WorkingMesh& w, const MatrixX3iR& F, const Field3& Nw) {
  if (w.identity) return Nw;
  Field3 N = Field3::Zero(F.rows(), 3);
  std::vector<char> kept(F.rows(), 0);
  for (size_t i = 0; i < w.face_of.size(); ++i) N.row(w.face_of[i]) = Nw.row(static_cast<Eigen::Index>(i)), kept[w.face_of[i]] = 1;
  // A left-out face: the mean of the kept faces' normals at its (welded) vertices.
  Field3 at_vertex = Field3::Zero(static_cast<Eigen::Index>(w.vertex_of.size()), 3);
  for (Eigen::Index i = 0; i < w.F.rows(); ++i)
    for (int k = 0; k < 3; ++k) at_vertex.row(w.F(i, k)) += Nw.row(i);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    if (kept[f]) continue;
    Eigen::RowVector3d n = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) n += at_vertex.row(w.vertex_of[F(f, k)]);
    double len = n.norm();
    if (!(len > 1e-12 * (1 + w.face_of.size())) && Nw.rows() > 0) {
      // No kept face at its vertices (or their normals cancel): the mean of all kept normals,
      // else the first kept face's, so that every output normal is a unit vector.
      n = Nw.colwise().sum();
      len = n.norm();
      if (!(len > 1e-12 * Nw.rows())) n = Nw.row(0), len = n.norm();
    }
    if (len > 0) N.row(f) = n / len;
  }
  return N;
}

}  // namespace mf
