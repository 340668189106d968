// Exceptions, the filter registry (declarations and run_filter) and the utilities every family shares.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>
#include <omp.h>

#include "bindings.h"
#include "common.h"
#include "graph.h"
#include "memory_guard.h"
#include "mesh_metrics.h"
#include "point_mesh_distance.h"
#include "progress.h"
#include "registry.h"
#include "threads.h"

namespace nb = nanobind;

namespace mfpy {

namespace {
const char* type_name(mf::ParamType t) {
  switch (t) {
    case mf::ParamType::Bool: return "bool";
    case mf::ParamType::Int: return "int";
    case mf::ParamType::Float: return "float";
    case mf::ParamType::Length: return "length";
    case mf::ParamType::Enum: return "enum";
    case mf::ParamType::Mesh: return "mesh";
  }
  return "?";
}

const char* type_name(mf::OutputType t) {
  switch (t) {
    case mf::OutputType::Int: return "int";
    case mf::OutputType::Float: return "float";
    case mf::OutputType::Bool: return "bool";
    case mf::OutputType::String: return "str";
    case mf::OutputType::FloatArray: return "float_array";
    case mf::OutputType::IntArray: return "int_array";
    case mf::OutputType::Matrix: return "matrix";
    case mf::OutputType::Colors: return "colors";
  }
  return "?";
}

const char* role_name(mf::OutputRole r) {
  switch (r) {
    case mf::OutputRole::Value: return "value";
    case mf::OutputRole::Vertices: return "vertices";
    case mf::OutputRole::FaceNormals: return "face_normals";
    case mf::OutputRole::Layer: return "layer";
    case mf::OutputRole::VertexAttribute: return "vertex_attribute";
    case mf::OutputRole::LayerAttribute: return "layer_attribute";
    case mf::OutputRole::VertexColors: return "vertex_colors";
  }
  return "?";
}

nb::dict declaration(const mf::FilterSpec& f) {
  nb::list params, outputs;
  for (const auto& p : f.params) {
    nb::dict d;
    d["name"] = p.name;
    d["display"] = p.display;
    d["type"] = type_name(p.type);
    d["default"] = p.default_value;
    d["min"] = p.min;
    d["max"] = p.max;
    d["choices"] = p.choices;
    d["help"] = p.help;
    d["automatic"] = p.automatic;
    params.append(d);
  }
  for (const auto& o : f.outputs) {
    nb::dict d;
    d["name"] = o.name;
    d["type"] = type_name(o.type);
    d["role"] = role_name(o.role);
    d["help"] = o.help;
    d["attribute"] = o.attribute;
    d["quality"] = o.quality;
    d["optional"] = o.optional;
    d["sources"] = o.sources;
    outputs.append(d);
  }
  nb::dict d;
  d["name"] = f.name;
  d["display"] = f.display;
  d["category"] = f.category;
  d["kind"] = f.kind;
  d["needs_faces"] = f.needs_faces;
  d["description"] = f.description;
  d["params"] = params;
  d["outputs"] = outputs;
  d["layer_label"] = f.layer_label;
  d["python_function"] = f.python_function;
  d["python_method"] = f.python_method;
  d["python_result"] = f.python_result;
  d["cli_command"] = f.cli_command;
  return d;
}


using MatrixXiR = Eigen::Matrix<int, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

mf::MatrixX3iR faces(const nb::DRef<const MatrixXiR>& F, const char* what) {
  if (F.rows() > 0 && F.cols() != 3)
    throw std::invalid_argument(std::string(what) + " must be #F by 3 (triangles), got " + std::to_string(F.cols()) +
                                " columns");
  mf::MatrixX3iR out(F.rows(), 3);
  for (Eigen::Index i = 0; i < F.rows(); ++i) out.row(i) = F.row(i);
  return out;
}

struct OwnedMesh {
  mf::MatrixXdR V;
  mf::MatrixX3iR F;
};

OwnedMesh owned(const nb::DRef<const mf::MatrixXdR>& V, const nb::DRef<const MatrixXiR>& F, bool needs_faces,
                const char* what) {
  if (needs_faces && V.cols() != 3)
    throw std::invalid_argument(std::string(what) + ": V must be #V by 3, got " + std::to_string(V.cols()) + " columns");
  return {mf::MatrixXdR(V), faces(F, what)};
}
}  // namespace

// Arrays become numpy arrays (int32 for IntArray, uint8 for Colors), scalars Python numbers.
nb::object to_python(mf::OutputValue&& v) {
  struct Visit {
    nb::object operator()(long long x) { return nb::int_(x); }
    nb::object operator()(double x) { return nb::float_(x); }
    nb::object operator()(bool x) { return nb::bool_(x); }
    nb::object operator()(std::string& x) { return nb::str(x.data(), x.size()); }
    nb::object operator()(std::vector<double>& x) {
      return nb::cast(Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size()))));
    }
    nb::object operator()(std::vector<int>& x) {
      return nb::cast(Eigen::VectorXi(Eigen::Map<const Eigen::VectorXi>(x.data(), static_cast<Eigen::Index>(x.size()))));
    }
    nb::object operator()(mf::MatrixXdR& x) { return nb::cast(std::move(x)); }
    nb::object operator()(mf::MatrixX3u8R& x) { return nb::cast(std::move(x)); }
  };
  return std::visit(Visit{}, v);
}

void bind_common(nb::module_& m) {
  // std::invalid_argument -> ValueError and std::bad_alloc -> MemoryError are nanobind's own.
  nb::exception<mf::Error>(m, "MeshFilterError", PyExc_RuntimeError);
  nb::exception<mf::Cancelled>(m, "Cancelled", PyExc_RuntimeError);
  // After Error: the translator registered last is tried first, and this one derives from Error.
  nb::exception<mf::InsufficientMemory>(m, "InsufficientMemory", PyExc_MemoryError);

  m.def(
      "memory_estimate",
      [](const std::string& kind, long long a, long long b) {
        if (kind == "sparsify") return mf::sparsify_memory_estimate(a, static_cast<int>(b), mf::KnnGraphOptions{}.k);
        if (kind == "octree") return mf::octree_memory_estimate(a, static_cast<int>(b));
        if (kind == "denoise" || kind == "l0") return mf::denoise_memory_estimate(a, b, kind == "l0");
        throw std::invalid_argument("memory_estimate: kind must be sparsify, octree, denoise or l0");
      },
      nb::arg("kind"), nb::arg("a"), nb::arg("b"),
      "Bytes the core expects a filter to need: sparsify or octree (points, dims), denoise or l0 (vertices, faces).");
  m.def(
      "squared_distances_to_mesh",
      // Contiguous float64 arrays are used in place (others are converted); the call keeps
      // them alive while the GIL is released.
      [](Eigen::Ref<const mf::MatrixXdR> P, Eigen::Ref<const mf::MatrixXdR> V, nb::DRef<const MatrixXiR> F,
         int threads) {
        if (P.cols() != 3 || V.cols() != 3) throw std::invalid_argument("points and vertices must be #N by 3");
        const mf::MatrixX3iR f = faces(F, "F");
        nb::gil_scoped_release release;
        const mf::ThreadScope scope(threads);
        return mf::squared_distances_to_mesh(P, V, f);
      },
      nb::arg("points"), nb::arg("V"), nb::arg("F"), nb::arg("threads") = 0,
      "Squared distance from each point to the triangle mesh (V, F): the core's AABB tree, parallel.");
  m.def(
      "squared_distances_both_ways",
      [](Eigen::Ref<const mf::MatrixXdR> VA, nb::DRef<const MatrixXiR> FA, Eigen::Ref<const mf::MatrixXdR> VB,
         nb::DRef<const MatrixXiR> FB, int threads) {
        if (VA.cols() != 3 || VB.cols() != 3) throw std::invalid_argument("vertices must be #N by 3");
        const mf::MatrixX3iR fa = faces(FA, "FA"), fb = faces(FB, "FB");
        nb::gil_scoped_release release;
        const mf::ThreadScope scope(threads);
        return mf::squared_distances_both_ways(VA, fa, VB, fb);
      },
      nb::arg("VA"), nb::arg("FA"), nb::arg("VB"), nb::arg("FB"), nb::arg("threads") = 0,
      "(from A's vertices then face centroids to B's surface, from B's to A's): squared distances.");
  m.def(
      "vertices_and_centroids",
      [](Eigen::Ref<const mf::MatrixXdR> V, nb::DRef<const MatrixXiR> F) {
        if (V.cols() != 3) throw std::invalid_argument("vertices must be #N by 3");
        const mf::MatrixX3iR f = faces(F, "F");
        nb::gil_scoped_release release;
        return mf::vertices_and_centroids(V, f);
      },
      nb::arg("V"), nb::arg("F"), "The mesh diff's samples: the vertices, then the face centroids.");
  m.def(
      "face_normal_angles_deg",
      [](Eigen::Ref<const mf::MatrixXdR> V, Eigen::Ref<const mf::MatrixXdR> Vref, nb::DRef<const MatrixXiR> F) {
        const mf::MatrixX3iR f = faces(F, "F");
        nb::gil_scoped_release release;
        return mf::face_normal_angles_deg(V, Vref, f);
      },
      nb::arg("V"), nb::arg("Vref"), nb::arg("F"),
      "Angles (degrees) between the face normals of (V, F) and (Vref, F); faces degenerate in either left out.");
  m.def(
      "topology_counts",
      [](nb::DRef<const MatrixXiR> F, long long nv) {
        const mf::MatrixX3iR f = faces(F, "F");
        const mf::TopologyCounts t = mf::topology_counts(f, nv);
        nb::dict d;
        d["boundary_loops"] = t.boundary_loops;
        d["components"] = t.components;
        d["non_manifold_edges"] = t.non_manifold_edges;
        d["closed"] = t.closed;
        return d;
      },
      nb::arg("F"), nb::arg("nv"),
      "Boundary loops, connected components, non-manifold edges and closedness of the faces F over nv vertices.");
  m.def("available_memory", &mf::available_memory,
        "Bytes the core considers available (MemAvailable, cgroup limit, $MESHFILTERS_MEMORY_LIMIT).");

  m.def("filter_specs", [] {
    nb::list out;
    for (const auto& f : mf::filters()) out.append(declaration(f.spec));
    return out;
  }, "The declaration of every filter: parameters and outputs (the single source of the front doors).");

  m.def(
      "run_filter",
      [](const std::string& name, nb::DRef<const mf::MatrixXdR> V, nb::DRef<const MatrixXiR> F, nb::dict params,
         nb::dict meshes, int threads, nb::object progress, double length_scale) {
        const mf::Filter& f = mf::find_filter(name);
        const mf::ParamValues given = values(name, params);
        const OwnedMesh mesh = owned(V, F, f.spec.needs_faces, "mesh");
        std::map<std::string, OwnedMesh> others;  // Mesh parameters: name -> (V, F)
        for (auto [k, x] : meshes) {
          nb::tuple t = nb::cast<nb::tuple>(x);
          if (t.size() != 2) throw std::invalid_argument(name + ": a mesh parameter is a (V, F) pair");
          others[nb::cast<std::string>(k)] =
              owned(nb::cast<nb::DRef<const mf::MatrixXdR>>(t[0]), nb::cast<nb::DRef<const MatrixXiR>>(t[1]),
                    f.spec.needs_faces, "reference");
        }
        mf::FilterInputs in;
        in.mesh = {&mesh.V, &mesh.F};
        for (const auto& kv : others) in.meshes[kv.first] = {&kv.second.V, &kv.second.F};
        in.threads = threads;
        mf::FilterResult r = run_released(progress, [&](mf::Progress* pr) {
          in.progress = pr;
          return mf::run_filter(f, in, given, length_scale);
        });
        nb::dict d;
        for (auto& kv : r) d[kv.first.c_str()] = to_python(std::move(kv.second));
        return d;
      },
      nb::arg("name"), nb::arg("V"), nb::arg("F"), nb::arg("params") = nb::dict(), nb::arg("meshes") = nb::dict(),
      nb::arg("threads") = 0, nb::arg("progress") = nb::none(), nb::arg("length_scale") = 1.0,
      "Runs the filter `name` on the mesh or cloud (V #V by d, F #F by 3 int32, 0 by 3 for a cloud) with the "
      "parameter values `params` (numbers: enum index, bool 0/1, absolute lengths; percentage defaults of "
      "`length_scale`) and `meshes` {parameter: (V, F)} for Mesh parameters. Returns a dict of its declared "
      "outputs.");

  m.def("max_threads", [] { return mf::thread_count(0); }, "Threads used when threads=0 (the idle processors now).");
}

mf::ParamValues values(const std::string& filter, const nb::dict& values) {
  mf::ParamValues v;
  for (auto [k, x] : values) {
    std::string key = nb::cast<std::string>(k);
    try {
      v[key] = nb::cast<double>(x);
    } catch (const nb::cast_error&) {
      throw std::invalid_argument(filter + ": parameter '" + key + "' must be a number, got " +
                                  nb::cast<std::string>(nb::str(nb::handle(x.type()).attr("__name__"))));
    }
  }
  return v;
}

}  // namespace mfpy
