#include "document_change.h"

#include <common/ml_document/mesh_model.h>
#include <common/mlexception.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "mesh_matrices.h"
#include "part_attributes.h"

namespace mfml {
namespace {

constexpr unsigned int kMoved = MeshModel::MM_VERTCOORD | MeshModel::MM_VERTNORMAL | MeshModel::MM_FACENORMAL;

unsigned int role_bits(const mf::OutputSpec& o) {
  switch (o.role) {
    case mf::OutputRole::Vertices: return kMoved;
    case mf::OutputRole::FaceNormals: return MeshModel::MM_FACENORMAL;
    case mf::OutputRole::VertexAttribute: return o.quality ? MeshModel::MM_VERTQUALITY : 0u;
    case mf::OutputRole::VertexColors: return MeshModel::MM_VERTCOLOR;
    default: return 0u;
  }
}

QVariant scalar(const mf::OutputValue& v) {
  if (const auto* i = std::get_if<long long>(&v)) {
    if (*i >= std::numeric_limits<int>::min() && *i <= std::numeric_limits<int>::max()) return static_cast<int>(*i);
    return static_cast<double>(*i);
  }
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* b = std::get_if<bool>(&v)) return *b;
  if (const auto* s = std::get_if<std::string>(&v)) return QString::fromStdString(*s);
  return {};
}

std::vector<double> as_doubles(const std::vector<int>& x) { return {x.begin(), x.end()}; }

// The new layer's points take the normal, and the colour and quality where the input has them,
// of their source input point (the layer attribute declared `sources`) when each point is its source
// (representative = nearest_input), else their part's means: mf::part_attributes, the definition
// the CLI and the numpy fallback use too; so do its custom per-vertex scalars. `part` is the part of
// every input point (empty: sources only). Computed before any change (it can throw), from the
// input layer as it was.
struct Carried {
  mf::MatrixXdR normals, colors, quality;  // #points by 3 / 4 / 1; colors, quality empty when absent
  std::vector<std::pair<std::string, std::vector<double>>> scalars;  // the custom per-vertex scalars
};

Carried carried_attributes(const MeshModel& input, const CMeshO& layer, const std::vector<int>& source,
                           const std::vector<double>& part) {
  const size_t n = source.size(), nv = input.cm.vert.size();
  if (layer.vert.size() != n) throw MLException("internal error: the new layer and its sources differ in size");
  // The document change sees results, not parameters: every point at its source's position is
  // nearest_input (or parts of one point, whose means are their points anyway).
  bool nearest = true;
  for (size_t i = 0; i < n && nearest; ++i) nearest = layer.vert[i].cP() == input.cm.vert[static_cast<size_t>(source[i])].cP();
  if (part.size() != nv) nearest = true;  // no parts declared: sources only
  std::vector<int> labels(nv, 0);
  if (!nearest)
    for (size_t v = 0; v < nv; ++v) labels[v] = static_cast<int>(part[v]);
  mf::MatrixXdR N(nv, 3), C(nv, 4), Q(nv, 1);
  for (size_t v = 0; v < nv; ++v) {
    const auto& from = input.cm.vert[v];
    for (int k = 0; k < 3; ++k) N(v, k) = from.cN()[k];
    for (int k = 0; k < 4; ++k) C(v, k) = from.cC()[k];
    Q(v, 0) = from.cQ();
  }
  using K = mf::AttributeKind;
  Carried c;
  c.normals = mf::part_attributes(N, K::Direction, labels, source, nearest);
  if (input.hasDataMask(MeshModel::MM_VERTCOLOR)) c.colors = mf::part_attributes(C, K::Color, labels, source, nearest);
  if (input.hasDataMask(MeshModel::MM_VERTQUALITY)) c.quality = mf::part_attributes(Q, K::Scalar, labels, source, nearest);
  using Alloc = vcg::tri::Allocator<CMeshO>;
  std::vector<std::string> names;
  Alloc::GetAllPerVertexAttribute<Scalarm>(input.cm, names);
  for (const std::string& name : names) {
    const auto h = Alloc::FindPerVertexAttribute<Scalarm>(input.cm, name);
    for (size_t v = 0; v < nv; ++v) Q(v, 0) = h[v];
    const mf::MatrixXdR x = mf::part_attributes(Q, K::Scalar, labels, source, nearest);
    c.scalars.emplace_back(name, std::vector<double>(x.data(), x.data() + x.size()));
  }
  return c;
}

void set_carried(MeshModel& layer, const Carried& c) {
  if (c.colors.rows() > 0) layer.updateDataMask(MeshModel::MM_VERTCOLOR);
  if (c.quality.rows() > 0) layer.updateDataMask(MeshModel::MM_VERTQUALITY);
  for (Eigen::Index i = 0; i < c.normals.rows(); ++i) {
    auto& to = layer.cm.vert[static_cast<size_t>(i)];
    to.N() = CMeshO::CoordType(static_cast<Scalarm>(c.normals(i, 0)), static_cast<Scalarm>(c.normals(i, 1)),
                               static_cast<Scalarm>(c.normals(i, 2)));
    if (c.colors.rows() > 0)
      for (int k = 0; k < 4; ++k) to.C()[k] = static_cast<unsigned char>(c.colors(i, k));
    if (c.quality.rows() > 0) to.Q() = static_cast<Scalarm>(c.quality(i, 0));
  }
  for (const auto& a : c.scalars) set_vertex_scalar_attribute(layer.cm, a.first, a.second);
}
}  // namespace

unsigned int static_post_condition(const mf::FilterSpec& spec) {
  unsigned int bits = 0;
  for (const auto& o : spec.outputs)
    if (!o.optional) bits |= role_bits(o);
  return bits;
}

DocumentChange document_change(const mf::FilterSpec& spec, mf::FilterResult&& result, size_t input_vertices) {
  // Everything the commit needs, converted now, so that the commit itself cannot fail half-way.
  struct Pending {
    std::shared_ptr<mf::MatrixXdR> vertices, normals;
    std::shared_ptr<mf::MatrixX3u8R> colors;
    std::shared_ptr<CMeshO> layer;
    std::vector<std::pair<std::string, std::vector<double>>> input_attributes, layer_attributes;
    std::vector<double> quality;
    std::vector<int> layer_sources;  // the input point of each new point, when declared
    std::vector<double> parts;       // the part of each input point (the labels in the quality)
    bool has_quality = false;
    std::string layer_label;
  };
  auto p = std::make_shared<Pending>();
  p->layer_label = spec.layer_label;
  DocumentChange out;
  for (const auto& o : spec.outputs) {
    auto it = result.find(o.name);
    if (it == result.end()) continue;  // an optional output not asked for
    out.post_condition |= role_bits(o);
    mf::OutputValue& v = it->second;
    switch (o.role) {
      case mf::OutputRole::Value: {
        QVariant q = scalar(v);  // an empty text is left out (pymeshlab would drop it)
        if (q.isValid() && !(q.type() == QVariant::String && q.toString().isEmpty())) out.result[o.name] = q;
        break;
      }
      case mf::OutputRole::Vertices: p->vertices = std::make_shared<mf::MatrixXdR>(std::move(std::get<mf::MatrixXdR>(v))); break;
      case mf::OutputRole::FaceNormals: p->normals = std::make_shared<mf::MatrixXdR>(std::move(std::get<mf::MatrixXdR>(v))); break;
      case mf::OutputRole::Layer: p->layer = std::make_shared<CMeshO>(point_cloud(std::get<mf::MatrixXdR>(v))); break;
      case mf::OutputRole::VertexAttribute: {
        std::vector<double> x = as_doubles(std::get<std::vector<int>>(v));
        if (o.quality) p->quality = x, p->has_quality = true, p->parts = x;
        p->input_attributes.emplace_back(o.attribute, std::move(x));
        break;
      }
      case mf::OutputRole::LayerAttribute: {
        const auto& x = std::get<std::vector<int>>(v);
        if (o.sources) {
          for (int i : x)
            if (i < 0 || static_cast<size_t>(i) >= input_vertices)
              throw MLException("internal error: a source point outside the input layer");
          p->layer_sources = x;
        }
        p->layer_attributes.emplace_back(o.attribute, as_doubles(x));
        break;
      }
      case mf::OutputRole::VertexColors: p->colors = std::make_shared<mf::MatrixX3u8R>(std::move(std::get<mf::MatrixX3u8R>(v))); break;
    }
  }
  out.commit = [p](MeshDocument& md, MeshModel& input) {
    if (p->layer) {  // first: it copies attributes of the input layer as it was
      Carried carried;
      if (!p->layer_sources.empty()) carried = carried_attributes(input, *p->layer, p->layer_sources, p->parts);
      MeshModel* layer = md.addNewMesh(
          *p->layer,
          unique_layer_label(md, base_name(input.label()) + " (" + QString::fromStdString(p->layer_label) + ")"), true);
      set_carried(*layer, carried);  // then the filter's own attributes, which win over carried names
      for (const auto& a : p->layer_attributes) set_vertex_scalar_attribute(layer->cm, a.first, a.second);
    }
    if (p->vertices) set_vertices(input.cm, *p->vertices);
    if (p->normals) set_face_normals(input.cm, *p->normals);
    for (const auto& a : p->input_attributes) set_vertex_scalar_attribute(input.cm, a.first, a.second);
    if (p->has_quality) {
      input.updateDataMask(MeshModel::MM_VERTQUALITY);
      for (size_t i = 0; i < p->quality.size(); ++i) input.cm.vert[i].Q() = static_cast<Scalarm>(p->quality[i]);
    }
    if (p->colors) {
      input.updateDataMask(MeshModel::MM_VERTCOLOR);
      for (Eigen::Index i = 0; i < p->colors->rows(); ++i)
        input.cm.vert[i].C() = vcg::Color4b((*p->colors)(i, 0), (*p->colors)(i, 1), (*p->colors)(i, 2), 255);
    }
  };
  return out;
}

}  // namespace mfml
