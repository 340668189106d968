#include "face_operators.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "parallel_chunks.h"
#include "threads.h"

namespace mf {

namespace {
// A row-major matrix built row by row, in parallel: row(r, add) calls add(column, value) for the
// entries of row r in any order (at most `most` of them). Within a row the columns end sorted
// and repeated columns are summed in the order they were added: the matrix setFromTriplets
// makes from the same entries listed row after row, bit for bit, without its scatter and
// transposed copy of every triplet (which made the operators a tenth of a TV run's time).
template <class Row>
void matrix_by_rows(SparseMatrixR& A, Eigen::Index rows, Eigen::Index cols, int most, Row&& row) {
  std::vector<int> count(rows), col(static_cast<size_t>(rows) * most);
  std::vector<double> val(col.size());
  for_chunks(scoped_threads(), rows, [&](Eigen::Index b, Eigen::Index e) {
    for (Eigen::Index r = b; r < e; ++r) {
      int* c = &col[r * most];
      double* v = &val[r * most];
      int n = 0;
      row(r, [&](int j, double x) {
        int at = n;  // insertion sort by column, a repeated column added to the first
        while (at > 0 && c[at - 1] > j) --at;
        if (at > 0 && c[at - 1] == j) {
          v[at - 1] += x;
          return;
        }
        for (int m = n; m > at; --m) c[m] = c[m - 1], v[m] = v[m - 1];
        c[at] = j;
        v[at] = x;
        ++n;
      });
      count[r] = n;
    }
  });
  A.resize(rows, cols);  // in place: Eigen 3.4's SparseMatrix has no move assignment
  Eigen::Index nnz = 0;
  for (Eigen::Index r = 0; r < rows; ++r) nnz += count[r];
  A.resizeNonZeros(nnz);
  int* outer = A.outerIndexPtr();
  outer[0] = 0;
  for (Eigen::Index r = 0; r < rows; ++r) outer[r + 1] = outer[r] + count[r];
  for_chunks(scoped_threads(), rows, [&](Eigen::Index b, Eigen::Index e) {
    for (Eigen::Index r = b; r < e; ++r) {
      std::copy_n(&col[r * most], count[r], A.innerIndexPtr() + outer[r]);
      std::copy_n(&val[r * most], count[r], A.valuePtr() + outer[r]);
    }
  });
}
}  // namespace

FaceOperators face_operators(const MatrixXdR& V, const MatrixX3iR& F, unsigned which) {
  return face_operators(V, F, mesh_topology(V, F, "face operators"), which);
}

// Long (about 90 lines): the paper's operators (5)-(18) in order, each a row rule that shares
// the topology and the lengths computed at the top.
FaceOperators face_operators(const MatrixXdR& V, const MatrixX3iR& F, MeshTopology topo, unsigned which) {
  FaceOperators op;
  op.topo = std::move(topo);
  const MeshTopology& t = op.topo;
  const int nf = t.num_faces, ne = t.num_edges;

  op.area = face_areas(V, F);
  op.edge_length.resize(ne);
  for (int e = 0; e < ne; ++e) op.edge_length[e] = (V.row(t.edges(e, 0)) - V.row(t.edges(e, 1))).norm();
  op.line_length.resize(3 * nf);
  op.line_active.assign(3 * static_cast<size_t>(nf), 0);
  for (int f = 0; f < nf; ++f) {
    const Eigen::RowVector3d bc = (V.row(F(f, 0)) + V.row(F(f, 1)) + V.row(F(f, 2))) / 3.0;
    for (int j = 0; j < 3; ++j) {
      op.line_length[3 * f + j] = (V.row(F(f, j)) - bc).norm();
      op.line_active[3 * f + j] = t.face_neighbors(f, (j + 1) % 3) >= 0 && t.face_neighbors(f, (j + 2) % 3) >= 0;
    }
  }
  // The local index of edge e in face f.
  auto local = [&t](int f, int e) {
    int k = 0;
    while (t.face_edges(f, k) != e) ++k;
    return k;
  };

  // (5)-(6): gradient, one row per edge; boundary rows stay empty.
  if (which & kGrad) matrix_by_rows(op.grad, ne, nf, 2, [&](Eigen::Index e, auto&& add) {
    if (t.is_boundary_edge(static_cast<int>(e))) return;
    for (int s = 0; s < 2; ++s) {
      const int f = t.edge_faces(e, s);
      add(f, t.face_edge_sign(f, local(f, static_cast<int>(e))));
    }
  });

  // (8): (div q)_tau = -1/s_tau sum_{e < tau interior} q_e sgn(e,tau) len(e).
  if (which & kDiv) matrix_by_rows(op.div, nf, ne, 3, [&](Eigen::Index f, auto&& add) {
    for (int k = 0; k < 3; ++k) {
      const int e = t.face_edges(f, k);
      if (!t.is_boundary_edge(e)) add(e, -t.face_edge_sign(f, k) * op.edge_length[e] / op.area[f]);
    }
  });

  // (9)-(11) with (10): [[u]]_l = u_{tau+} + u_{tau-} - 2 u_tau on active lines, else 0.
  if (which & kGrad2) matrix_by_rows(op.grad2, 3 * nf, nf, 3, [&](Eigen::Index l, auto&& add) {
    if (!op.line_active[l]) return;
    const Eigen::Index f = l / 3;
    const int j = static_cast<int>(l % 3);
    add(t.face_neighbors(f, (j + 1) % 3), 1.0);
    add(t.face_neighbors(f, (j + 2) % 3), 1.0);
    add(static_cast<int>(f), -2.0);
  });

  // (13): ((grad2)* p)_tau = 1/s_tau ( sum_{l in B2(tau), active} p_l len(l)
  //                                   - 2 sum_{l in B1(tau), active} p_l len(l) ),
  // B2(tau): for each face tau' across an interior edge e of tau, the two lines of tau' at the
  // endpoints of e (those lines have e as e+ or e-, so tau is their tau+ or tau-).
  if (which & kGrad2Adjoint) matrix_by_rows(op.grad2_adjoint, nf, 3 * nf, 9, [&](Eigen::Index f, auto&& add) {
    for (int j = 0; j < 3; ++j) {
      const int l = static_cast<int>(3 * f + j);
      if (op.line_active[l]) add(l, -2.0 * op.line_length[l] / op.area[f]);
    }
    for (int k = 0; k < 3; ++k) {
      const int g = t.face_neighbors(f, k);
      if (g < 0) continue;
      const int kg = local(g, t.face_edges(f, k));
      for (int jg : {(kg + 1) % 3, (kg + 2) % 3}) {  // the endpoints of e in g
        const int l = 3 * g + jg;
        if (op.line_active[l]) add(l, op.line_length[l] / op.area[f]);
      }
    }
  });

  // (18): Delta u|_tau = -1/s_tau sum_{interior e = tau cap tau_i} (u_tau - u_tau_i) len(e).
  if (which & kLaplacian) matrix_by_rows(op.laplacian, nf, nf, 6, [&](Eigen::Index f, auto&& add) {
    for (int k = 0; k < 3; ++k) {
      const int g = t.face_neighbors(f, k);
      if (g < 0) continue;
      const double c = op.edge_length[t.face_edges(f, k)] / op.area[f];
      add(static_cast<int>(f), -c);
      add(g, c);
    }
  });
  return op;
}

namespace {
double weighted_inner(const Eigen::VectorXd& w, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                      const char* what) {
  require(a.rows() == w.size() && b.rows() == w.size() && a.cols() == b.cols(),
          std::string("inner product on ") + what + ": field sizes do not match the mesh");
  return (a.cwiseProduct(b).rowwise().sum().array() * w.array()).sum();
}
}  // namespace

double inner_faces(const FaceOperators& op, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return weighted_inner(op.area, a, b, "faces");
}
double inner_edges(const FaceOperators& op, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return weighted_inner(op.edge_length, a, b, "edges");
}
double inner_lines(const FaceOperators& op, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return weighted_inner(op.line_length, a, b, "lines");
}

}  // namespace mf
