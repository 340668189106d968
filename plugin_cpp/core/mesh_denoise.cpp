#include "mesh_denoise.h"

#include <chrono>

#include "working_mesh.h"

namespace mf {
namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
// The bar's slices (percent of the run): normal filtering took 55-60 % of the time on the dragon
// and the rabbit, the folding-free update the rest; l0 denoising, with its factorisations, about
// 85 % when the folding-free update follows it.
constexpr double kFilterShare = 55, kL0Share = 85;
// Runs `run(F')` on the working mesh (working_mesh.h) and maps its result back to the input's
// vertices and faces.
template <class Run>
DenoiseResult on_working_mesh(const MatrixXdR& V, const MatrixX3iR& F, const char* who, Run&& run) {
  const WorkingMesh w = working_mesh(V, F, who);
  if (w.identity) return run(F);
  DenoiseResult r = run(w.F);
  r.V = input_vertices(w, r.V);
  r.update.V = r.V;
  r.filter.normals = input_face_normals(w, F, r.filter.normals);
  return r;
}

template <class Filter>
DenoiseResult two_stage(const MatrixXdR& V, const MatrixX3iR& F, const VertexUpdateOptions& update,
                        Progress* progress, Filter&& filter) {
  update.validate();
  DenoiseResult r;
  auto t0 = std::chrono::steady_clock::now();
  {
    Progress::Span span(progress, 0, kFilterShare);
    r.filter = filter();
  }
  r.seconds_filter = since(t0);
  t0 = std::chrono::steady_clock::now();
  {
    Progress::Span span(progress, kFilterShare, 100);
    // The filter has checked (V, F) with mesh_topology (more strictly: degenerate faces too).
    r.update = update_vertices(V, F, r.filter.normals, update, progress, /*faces_checked=*/true);
  }
  r.seconds_update = since(t0);
  r.V = r.update.V;
  return r;
}

// l0 minimisation, then (optionally) the folding-free update from its face normals.
DenoiseResult l0_stages(const MatrixXdR& V, const MatrixX3iR& F, const L0DenoiseOptions& opt,
                        const VertexUpdateOptions* folding_free, Progress* progress) {
  DenoiseResult r;
  auto t0 = std::chrono::steady_clock::now();
  Progress::Span span(progress, 0, folding_free ? kL0Share : 100);
  L0DenoiseResult l0 = l0_denoise(V, F, opt, progress);
  span.end();
  r.filter.normals = face_normals(l0.V, F);
  r.filter.iterations = l0.iterations;
  r.filter.converged = true;  // the schedule has a fixed length
  r.filter.energy = l0.energy;
  r.filter.scale = l0.scale;
  r.seconds_filter = since(t0);
  t0 = std::chrono::steady_clock::now();
  if (folding_free) {
    VertexUpdateOptions u = *folding_free;
    u.method = VertexUpdateMethod::FoldingFree;
    Progress::Span update_span(progress, kL0Share, 100);
    r.update = update_vertices(V, F, r.filter.normals, u, progress, /*faces_checked=*/true);  // by l0_denoise
  } else {
    r.update.V = std::move(l0.V);
    r.update.foldovers = count_foldovers(r.update.V, F, r.filter.normals);
  }
  r.seconds_update = since(t0);
  r.V = r.update.V;
  return r;
}

}  // namespace

DenoiseResult denoise_high_order(const MatrixXdR& V, const MatrixX3iR& F, const HighOrderOptions& filter,
                                 const VertexUpdateOptions& update, Progress* progress) {
  filter.validate();
  return on_working_mesh(V, F, "high-order normal filtering", [&](const MatrixX3iR& Fw) {
    return two_stage(V, Fw, update, progress, [&] { return high_order_normal_filtering(V, Fw, filter, progress); });
  });
}

DenoiseResult denoise_laplacian(const MatrixXdR& V, const MatrixX3iR& F, const LaplacianOptions& filter,
                                const VertexUpdateOptions& update, Progress* progress) {
  filter.validate();
  return on_working_mesh(V, F, "l1-Laplacian normal filtering", [&](const MatrixX3iR& Fw) {
    return two_stage(V, Fw, update, progress, [&] { return laplacian_normal_filtering(V, Fw, filter, progress); });
  });
}

DenoiseResult denoise_tv(const MatrixXdR& V, const MatrixX3iR& F, const TvOptions& filter,
                         const VertexUpdateOptions& update, Progress* progress) {
  filter.validate();
  return on_working_mesh(V, F, "TV normal filtering", [&](const MatrixX3iR& Fw) {
    return two_stage(V, Fw, update, progress, [&] { return tv_normal_filtering(V, Fw, filter, progress); });
  });
}

DenoiseResult denoise_bilateral(const MatrixXdR& V, const MatrixX3iR& F, const BilateralOptions& filter,
                                const VertexUpdateOptions& update, Progress* progress) {
  filter.validate();
  return on_working_mesh(V, F, "bilateral normal filtering", [&](const MatrixX3iR& Fw) {
    return two_stage(V, Fw, update, progress, [&] { return bilateral_normal_filtering(V, Fw, filter, progress); });
  });
}

DenoiseResult denoise_l0(const MatrixXdR& V, const MatrixX3iR& F, const L0DenoiseOptions& opt,
                         const VertexUpdateOptions* folding_free, Progress* progress) {
  opt.validate();
  if (folding_free) folding_free->validate();
  return on_working_mesh(V, F, "l0 denoising",
                         [&](const MatrixX3iR& Fw) { return l0_stages(V, Fw, opt, folding_free, progress); });
}

}  // namespace mf
