#include "archimedes/outputs/result_file.h"

#include <H5Cpp.h>
#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "archimedes/core/error.h"
#include "archimedes/core/names.h"
#include "archimedes/outputs/batch_file.h"
#include "archimedes/outputs/result_layout.h"
#include "archimedes/planning/plan_text.h"

namespace archimedes {

namespace {

H5::StrType VariableString() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

void StringAttribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  const H5::StrType type = VariableString();
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, value);
}

void IntAttribute(H5::H5Object& object, const std::string& name, long long value) {
  H5::Attribute attribute =
      object.createAttribute(name, H5::PredType::NATIVE_LLONG, H5::DataSpace(H5S_SCALAR));
  attribute.write(H5::PredType::NATIVE_LLONG, &value);
}

// A write that converts (variable-length strings) goes through a buffer HDF5 zero-fills
// first, 1 MiB unless told: sized to the elements written instead (filling it was most of a
// small result's write time).
H5::DSetMemXferPropList ConversionBuffer(std::size_t elements, std::size_t element_bytes) {
  H5::DSetMemXferPropList transfer;
  transfer.setBuffer(std::max<std::size_t>(4096, elements * element_bytes), nullptr, nullptr);
  return transfer;
}

void Strings(H5::Group& group, const std::string& name, const std::vector<std::string>& values) {
  const H5::StrType type = VariableString();
  const hsize_t dims[1] = {values.size()};
  H5::DataSet set = group.createDataSet(name, type, H5::DataSpace(1, dims));
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& v : values) pointers.push_back(v.c_str());
  if (!values.empty()) {
    set.write(pointers.data(), type, H5::DataSpace::ALL, H5::DataSpace::ALL,
              ConversionBuffer(values.size(), sizeof(hvl_t)));
  }
}

// Arrays of more than this many values are stored in deflate-compressed chunks (the sequence
// graphs are most of a result's bytes).
constexpr std::size_t kCompressFrom = 4096;

template <typename T>
void Array(H5::Group& group, const std::string& name, const std::vector<hsize_t>& dims,
           const std::vector<T>& values, const H5::PredType& type) {
  H5::DSetCreatPropList properties;
  if (values.size() > kCompressFrom && !dims.empty() && dims[0] > 0) {
    std::vector<hsize_t> chunk = dims;
    const hsize_t row = values.size() / dims[0];
    chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(dims[0], (1 << 16) / std::max<hsize_t>(1, row)));
    properties.setChunk(static_cast<int>(chunk.size()), chunk.data());
    properties.setDeflate(4);
  }
  H5::DataSet set = group.createDataSet(
      name, type, H5::DataSpace(static_cast<int>(dims.size()), dims.data()), properties);
  if (!values.empty()) set.write(values.data(), type);
}

herr_t CollectDataset(hid_t, const char* name, const H5O_info_t* info, void* paths) {
  if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(paths)->push_back(std::string("/") + name);
  return 0;
}

// Every dataset's description and units, from the layout (ResultDatasets).
void Describe(H5::H5File& file, const std::string& unit) {
  std::vector<std::string> paths;
  if (H5Ovisit2(file.getId(), H5_INDEX_NAME, H5_ITER_INC, CollectDataset, &paths, H5O_INFO_BASIC) < 0) {
    throw std::runtime_error("cannot list the datasets written");
  }
  for (const std::string& path : paths) {
    const DatasetInfo* info = FindResultDataset(path);
    if (!info) throw std::logic_error(fmt::format("result.h5: {} is not in the layout (result_layout.cc)", path));
    H5::DataSet set = file.openDataSet(path);
    StringAttribute(set, "description", info->description);
    if (const std::string units = UnitsOf(info->quantity, unit); !units.empty()) StringAttribute(set, "units", units);
  }
}

void StringArrayAttribute(H5::H5Object& object, const std::string& name,
                          const std::vector<std::string>& values) {
  const H5::StrType type = VariableString();
  const hsize_t dims[1] = {values.size()};
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(1, dims));
  std::vector<const char*> pointers;
  for (const std::string& v : values) pointers.push_back(v.c_str());
  if (!values.empty()) attribute.write(type, pointers.data());
}

void DoubleAttribute(H5::H5Object& object, const std::string& name, double value) {
  H5::Attribute attribute =
      object.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  attribute.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void Vectors(H5::Group& group, const std::string& name, const std::vector<Vec3>& values) {
  std::vector<double> flat;
  flat.reserve(3 * values.size());
  for (const Vec3& v : values) flat.insert(flat.end(), {v.x(), v.y(), v.z()});
  Array(group, name, {values.size(), 3}, flat, H5::PredType::NATIVE_DOUBLE);
}

// H5::Exception is not a std::exception; convert at this module's border.
template <typename Fn>
void Guarded(const std::filesystem::path& file, const char* what, Fn&& fn) {
  try {
    fn();
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("writing {} to '{}' failed: {} ({})", what,
                                         file.string(), e.getDetailMsg(), e.getFuncName()));
  }
}

}  // namespace

struct ResultFileWriter::File {
  H5::H5File h5;
};

ResultFileWriter::ResultFileWriter(std::filesystem::path path) : path_(std::move(path)) {
  H5::Exception::dontPrint();
  temporary_ = TemporaryPathFor(path_);
  interruptible_ = std::make_unique<ScopedTemporary>(temporary_);
  try {
    file_ = std::make_unique<File>(File{H5::H5File(temporary_.string(), H5F_ACC_TRUNC)});
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("cannot create '{}': {}", temporary_.string(),
                                         e.getDetailMsg()));
  }
}

ResultFileWriter::~ResultFileWriter() {
  if (committed_) return;
  file_.reset();
  std::error_code ec;
  std::filesystem::remove(temporary_, ec);
}

void ResultFileWriter::WriteHeader(const ResultHeader& header) {
  Guarded(temporary_, "the header", [&] {
    H5::Group root = file_->h5.openGroup("/");
    StringAttribute(root, "format", "archimedes-result");
    IntAttribute(root, "format_version", kResultFormatVersion);
    StringAttribute(root, "tool_version", header.tool_version);
    std::error_code ec;
    const std::filesystem::path absolute = std::filesystem::absolute(header.input, ec);
    StringAttribute(root, "input", ec ? header.input : absolute.lexically_normal().string());
    StringAttribute(root, "input_as_given", header.input);
    StringAttribute(root, "units", header.units);
    units_ = header.units;
    StringAttribute(root, "parameters", header.parameters_json);
  });
}

void ResultFileWriter::WriteParts(const Assembly& assembly) {
  Guarded(temporary_, "/parts", [&] {
    H5::Group group = file_->h5.createGroup("/parts");
    const std::size_t n = assembly.parts.size();
    std::vector<std::string> names, bases, sources;
    std::vector<double> transforms, bounds;
    std::vector<long long> triangles, vertices;
    std::vector<double> deflections;
    for (const Part& part : assembly.parts) {
      deflections.push_back(part.deflection);
      names.push_back(part.name);
      bases.push_back(part.base_name);
      sources.push_back(part.source);
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) transforms.push_back(part.transform(r, c));
      }
      for (int k = 0; k < 3; ++k) bounds.push_back(part.bounds.min[k]);
      for (int k = 0; k < 3; ++k) bounds.push_back(part.bounds.max[k]);
      triangles.push_back(static_cast<long long>(part.mesh.triangles.size()));
      vertices.push_back(static_cast<long long>(part.mesh.vertices.size()));
    }
    Strings(group, "name", names);
    Strings(group, "base_name", bases);
    Strings(group, "source", sources);
    Array(group, "transform", {n, 4, 4}, transforms, H5::PredType::NATIVE_DOUBLE);
    Array(group, "bounds", {n, 6}, bounds, H5::PredType::NATIVE_DOUBLE);
    Array(group, "triangles", {n}, triangles, H5::PredType::NATIVE_LLONG);
    Array(group, "vertices", {n}, vertices, H5::PredType::NATIVE_LLONG);
    Array(group, "deflection", {n}, deflections, H5::PredType::NATIVE_DOUBLE);
  });
  // The declared tool operations, so that programs made from plan.txt can name the tools.
  Guarded(temporary_, "/declarations", [&] {
    H5::Group group = file_->h5.createGroup("/declarations");
    H5::Group tools = group.createGroup("tool_operations");
    const auto& declared = assembly.declarations.tools;
    std::vector<std::string> names;
    std::vector<long long> parts;
    std::vector<double> points, directions;
    for (const ResolvedTool& t : declared) {
      names.push_back(t.tool);
      parts.push_back(t.part_a);
      parts.push_back(t.part_b);
      for (int k = 0; k < 3; ++k) points.push_back(t.point[k]);
      for (int k = 0; k < 3; ++k) directions.push_back(t.direction[k]);
    }
    const hsize_t k = declared.size();
    Strings(tools, "tool", names);
    Array(tools, "parts", {k, 2}, parts, H5::PredType::NATIVE_LLONG);
    Array(tools, "point", {k, 3}, points, H5::PredType::NATIVE_DOUBLE);
    Array(tools, "direction", {k, 3}, directions, H5::PredType::NATIVE_DOUBLE);
  });
}

void ResultFileWriter::WriteInferredFits(std::span<const InferredFit> fits) {
  Guarded(temporary_, "/declarations/inferred", [&] {
    H5::Group group = file_->h5.createGroup("/declarations/inferred");
    std::vector<std::string> kinds, evidence;
    std::vector<long long> parts;
    std::vector<double> directions, points, radii, interference;
    for (const InferredFit& f : fits) {
      kinds.push_back(FitKindName(f.kind));
      evidence.push_back(f.evidence);
      parts.push_back(f.part);
      parts.push_back(f.onto);
      for (int k = 0; k < 3; ++k) directions.push_back(f.direction[k]);
      for (int k = 0; k < 3; ++k) points.push_back(f.axis_point[k]);
      radii.push_back(f.radius);
      interference.push_back(f.interference);
    }
    const hsize_t k = fits.size();
    Strings(group, "kind", kinds);
    Array(group, "parts", {k, 2}, parts, H5::PredType::NATIVE_LLONG);
    Array(group, "direction", {k, 3}, directions, H5::PredType::NATIVE_DOUBLE);
    Array(group, "axis_point", {k, 3}, points, H5::PredType::NATIVE_DOUBLE);
    Array(group, "radius", {k}, radii, H5::PredType::NATIVE_DOUBLE);
    Array(group, "interference", {k}, interference, H5::PredType::NATIVE_DOUBLE);
    Strings(group, "evidence", evidence);
  });
}

void ResultFileWriter::WriteValidation(const ValidationReport& report,
                                       const Diagnostics& diagnostics) {
  Guarded(temporary_, "/validation", [&] {
    H5::Group group = file_->h5.createGroup("/validation");
    std::vector<std::string> codes, messages;
    std::vector<long long> counts;
    for (const Warning& w : diagnostics.warnings()) {
      codes.push_back(w.code);
      messages.push_back(w.message);
      counts.push_back(w.count);
    }
    Strings(group, "warning_code", codes);
    Strings(group, "warning_message", messages);
    Array(group, "warning_count", {counts.size()}, counts, H5::PredType::NATIVE_LLONG);

    std::vector<int> pairs;
    std::vector<double> depth, area;
    for (const Interpenetration& i : report.interpenetrations) {
      pairs.push_back(i.part_a);
      pairs.push_back(i.part_b);
      depth.push_back(i.max_depth);
      area.push_back(i.area);
    }
    Array(group, "part_tolerance", {report.part_tolerances.size()}, report.part_tolerances,
          H5::PredType::NATIVE_DOUBLE);
    std::vector<int> inside;
    for (const Interpenetration& i : report.interpenetrations) inside.push_back(i.inside);
    const hsize_t m = report.interpenetrations.size();
    Array(group, "interpenetration_inside", {m}, inside, H5::PredType::NATIVE_INT);
    Array(group, "interpenetration_pairs", {m, 2}, pairs, H5::PredType::NATIVE_INT);
    Array(group, "interpenetration_depth", {m}, depth, H5::PredType::NATIVE_DOUBLE);
    Array(group, "interpenetration_area", {m}, area, H5::PredType::NATIVE_DOUBLE);

    std::vector<long long> degenerate, boundary, non_manifold;
    for (const PartMeshReport& r : report.meshes) {
      degenerate.push_back(static_cast<long long>(r.degenerate_triangles_dropped));
      boundary.push_back(static_cast<long long>(r.boundary_edges));
      non_manifold.push_back(static_cast<long long>(r.non_manifold_edges));
    }
    const hsize_t n = report.meshes.size();
    Array(group, "degenerate_triangles_dropped", {n}, degenerate, H5::PredType::NATIVE_LLONG);
    Array(group, "boundary_edges", {n}, boundary, H5::PredType::NATIVE_LLONG);
    Array(group, "non_manifold_edges", {n}, non_manifold, H5::PredType::NATIVE_LLONG);
  });
}

void ResultFileWriter::WriteRemovability(const RemovabilityResult& r) {
  Guarded(temporary_, "/contacts, /directions and /blocking", [&] {
    H5::Group contacts = file_->h5.createGroup("/contacts");
    const hsize_t c = r.contacts.size();
    std::vector<int> pairs;
    std::vector<std::string> types;
    std::vector<double> area;
    std::vector<Vec3> normal, axis, centroid, normals;
    std::vector<double> normal_area;
    std::vector<long long> offsets = {0};
    std::vector<int> exact, fitted;
    std::vector<double> radius;
    for (const Contact& contact : r.contacts) {
      exact.push_back(contact.patch.exact);
      fitted.push_back(contact.patch.fitted);
      const bool on_surface = contact.patch.exact || contact.patch.fitted;
      radius.push_back(on_surface ? contact.patch.surface.radius : 0.0);
      pairs.push_back(contact.part_a);
      pairs.push_back(contact.part_b);
      types.push_back(kernels::ContactTypeName(contact.patch.type));
      area.push_back(contact.patch.area);
      normal.push_back(contact.patch.normal);
      axis.push_back(contact.patch.axis);
      centroid.push_back(contact.patch.centroid);
      for (const auto& cluster : contact.patch.normals) {
        normals.push_back(cluster.normal);
        normal_area.push_back(cluster.area);
      }
      offsets.push_back(static_cast<long long>(normals.size()));
    }
    Array(contacts, "pairs", {c, 2}, pairs, H5::PredType::NATIVE_INT);
    Strings(contacts, "type", types);
    Array(contacts, "exact", {c}, exact, H5::PredType::NATIVE_INT);
    Array(contacts, "fitted", {c}, fitted, H5::PredType::NATIVE_INT);
    Array(contacts, "radius", {c}, radius, H5::PredType::NATIVE_DOUBLE);
    Array(contacts, "area", {c}, area, H5::PredType::NATIVE_DOUBLE);
    Vectors(contacts, "normal", normal);
    Vectors(contacts, "axis", axis);
    Vectors(contacts, "centroid", centroid);
    Array(contacts, "normal_offset", {offsets.size()}, offsets, H5::PredType::NATIVE_LLONG);
    Vectors(contacts, "normals", normals);
    Array(contacts, "normal_area", {normal_area.size()}, normal_area, H5::PredType::NATIVE_DOUBLE);
    std::vector<int> liaisons;
    for (const auto& [a, b] : r.liaisons) liaisons.insert(liaisons.end(), {a, b});
    Array(contacts, "liaisons", {r.liaisons.size(), 2}, liaisons, H5::PredType::NATIVE_INT);

    H5::Group root = file_->h5.openGroup("/");
    Vectors(root, "directions", r.directions);
    H5::DataSet directions = file_->h5.openDataSet("/directions");
    std::vector<std::string> origins;
    for (DirectionOrigin o : r.direction_origins) origins.push_back(DirectionOriginName(o));
    StringArrayAttribute(directions, "origin", origins);

    const hsize_t dims[3] = {static_cast<hsize_t>(r.blocking.directions()),
                             static_cast<hsize_t>(r.blocking.parts()),
                             static_cast<hsize_t>(r.blocking.parts())};
    // Chunks of about 4 MiB (whole rows of one direction), written one slab at a time: the
    // relation of 10,000 parts over 26 directions is 2.6 GB as bytes.
    const hsize_t rows_per_chunk =
        dims[2] > 0 ? std::clamp<hsize_t>((hsize_t{1} << 22) / dims[2], 1, dims[1]) : 1;
    H5::DSetCreatPropList properties;
    if (dims[0] * dims[1] * dims[2] > 0) {
      const hsize_t chunk[3] = {1, rows_per_chunk, dims[2]};
      properties.setChunk(3, chunk);
      properties.setDeflate(4);
    }
    H5::DataSet blocking = file_->h5.createDataSet("/blocking", H5::PredType::NATIVE_UINT8,
                                                   H5::DataSpace(3, dims), properties);
    std::vector<std::uint8_t> slab;
    H5::DataSpace file_space = blocking.getSpace();
    for (hsize_t d = 0; d < dims[0]; ++d) {
      for (hsize_t first = 0; first < dims[1]; first += rows_per_chunk) {
        const hsize_t rows = std::min(rows_per_chunk, dims[1] - first);
        slab.resize(rows * dims[2]);
        r.blocking.DenseRows(static_cast<int>(d), static_cast<int>(first), slab);
        const hsize_t start[3] = {d, first, 0}, count[3] = {1, rows, dims[2]};
        file_space.selectHyperslab(H5S_SELECT_SET, count, start);
        blocking.write(slab.data(), H5::PredType::NATIVE_UINT8, H5::DataSpace(3, count),
                       file_space);
      }
    }
    DoubleAttribute(blocking, "raster_pixel", r.raster.FinestPixel());
    DoubleAttribute(blocking, "raster_pixel_max", r.raster.CoarsestPixel());
    IntAttribute(blocking, "renders", static_cast<long long>(r.stats.renders));
    IntAttribute(blocking, "pair_tests", static_cast<long long>(r.stats.pair_tests));
    IntAttribute(blocking, "shared_pair_tests", static_cast<long long>(r.stats.shared_pair_tests));
    IntAttribute(blocking, "ambiguous_settled_by_rays", static_cast<long long>(r.stats.ambiguous));
    IntAttribute(blocking, "settled_by_contacts",
                 static_cast<long long>(r.stats.settled_by_contacts));
    IntAttribute(blocking, "settled_by_spheres",
                 static_cast<long long>(r.stats.settled_by_spheres));
  });
}

namespace {

void WriteCount(H5::Group& group, const std::string& name, const planning::ExactCount& count) {
  StringAttribute(group, name, count.decimal);
  DoubleAttribute(group, "log10_" + name, count.log10);
  IntAttribute(group, name + "_exact", count.exact ? 1 : 0);
  IntAttribute(group, name + "_states", static_cast<long long>(count.states));
  IntAttribute(group, name + "_work", static_cast<long long>(count.work));
  DoubleAttribute(group, name + "_seconds", count.seconds);
  if (!count.exact) StringAttribute(group, name + "_stopped_by", count.stopped_by);
  if (!count.bound_from.empty()) StringAttribute(group, name + "_bound_from", count.bound_from);
}

// Membership matrix (states x parts) of a graph's states.
void WriteStates(H5::Group& group, const std::vector<planning::PartSet>& states, int parts) {
  std::vector<std::uint8_t> member(states.size() * parts, 0);
  for (std::size_t s = 0; s < states.size(); ++s) {
    states[s].ForEach([&](int p) { member[s * parts + p] = 1; });
  }
  Array(group, "states", {states.size(), static_cast<hsize_t>(parts)}, member,
        H5::PredType::NATIVE_UINT8);
}

void WriteGraph(H5::Group& parent, const std::string& name, const planning::StateGraph& graph,
                int parts, bool linear) {
  H5::Group group = parent.createGroup(name);
  IntAttribute(group, "complete", graph.complete ? 1 : 0);
  WriteStates(group, graph.states, parts);
  std::vector<int> edges;
  if (linear) {
    for (const auto& e : graph.linear_edges) edges.insert(edges.end(), {e.from, e.to, e.part, e.direction});
    Array(group, "edges", {graph.linear_edges.size(), 4}, edges, H5::PredType::NATIVE_INT);
    StringAttribute(group, "edges_columns", "from, to, part, direction");
  } else {
    for (const auto& e : graph.split_edges) edges.insert(edges.end(), {e.node, e.moving, e.rest, e.direction});
    Array(group, "edges", {graph.split_edges.size(), 4}, edges, H5::PredType::NATIVE_INT);
    StringAttribute(group, "edges_columns", "node, moving, rest, direction");
  }
}

}  // namespace

void ResultFileWriter::WriteSequences(const planning::SequenceResult& r) {
  Guarded(temporary_, "/sequences and /plan", [&] {
    using planning::CostTerms;
    const int n = r.problem.parts;
    H5::Group group = file_->h5.createGroup("/sequences");
    WriteCount(group, "count_linear", r.counts.linear);
    WriteCount(group, "count_trees", r.counts.trees);
    if (r.counts.standing) WriteCount(group, "count_linear_standing", *r.counts.standing);
    if (r.counts.standing_trees)
      WriteCount(group, "count_trees_standing", *r.counts.standing_trees);
    IntAttribute(group, "feasible", r.feasible ? 1 : 0);
    IntAttribute(group, "workcell", r.problem.workcell ? 1 : 0);
    std::string proof;
    for (const std::string& line : r.proof) proof += line + "\n";
    StringAttribute(group, "infeasibility", proof);
    std::string notes;
    for (const std::string& line : r.notes) notes += line + "\n";
    StringAttribute(group, "notes", notes);
    if (!r.ranked.empty()) DoubleAttribute(group, "best_cost", r.ranked.front().cost);
    IntAttribute(group, "stability", r.problem.stability ? 1 : 0);
    if (r.problem.stability)
      DoubleAttribute(group, "friction", r.problem.stability->model().friction);
    DoubleAttribute(group, "score", r.score.score);
    DoubleAttribute(group, "score_cost", r.score.cost);
    DoubleAttribute(group, "score_directions", r.score.directions);
    DoubleAttribute(group, "score_freedom", r.score.freedom);
    DoubleAttribute(group, "score_free_parts", r.score.free_parts);

    H5::Group ranked = group.createGroup("ranked");
    const hsize_t k = r.ranked.size();
    const hsize_t t = CostTerms::kNames.size();
    std::vector<double> cost;
    std::vector<int> terms, order, linear, optimal;
    std::vector<std::string> text, origin, grasps;
    for (const planning::Plan& plan : r.ranked) {
      cost.push_back(plan.cost);
      for (int v : plan.terms.Values()) terms.push_back(v);
      std::vector<int> sequence = planning::AssemblyOrder(plan);
      sequence.resize(n, -1);
      order.insert(order.end(), sequence.begin(), sequence.end());
      text.push_back(planning::FormatPlan(r.problem, plan));
      linear.push_back(plan.linear ? 1 : 0);
      optimal.push_back(plan.optimal ? 1 : 0);
      origin.push_back(plan.origin);
      std::string chosen;
      for (const planning::PlanStep& step : plan.steps) {
        if (step.kind == planning::StepKind::kMate && !step.grasp.empty()) {
          chosen += r.problem.names[step.moving.First()] + ": " + step.grasp + "\n";
        }
      }
      grasps.push_back(chosen);
    }
    Array(ranked, "cost", {k}, cost, H5::PredType::NATIVE_DOUBLE);
    Array(ranked, "terms", {k, t}, terms, H5::PredType::NATIVE_INT);
    H5::DataSet terms_set = ranked.openDataSet("terms");
    StringArrayAttribute(terms_set, "names",
                         std::vector<std::string>(CostTerms::kNames.begin(), CostTerms::kNames.end()));
    Array(ranked, "order", {k, static_cast<hsize_t>(n)}, order, H5::PredType::NATIVE_INT);
    Strings(ranked, "steps", text);
    Array(ranked, "linear", {k}, linear, H5::PredType::NATIVE_INT);
    Array(ranked, "optimal", {k}, optimal, H5::PredType::NATIVE_INT);
    Strings(ranked, "origin", origin);
    Strings(ranked, "grasps", grasps);
    // Stability under gravity: per plan, 1 when every state was checked and stands (0: the
    // rule was off); per plan and step, the sideways margin after it (NaN past its steps).
    std::size_t longest = 0;
    for (const planning::Plan& plan : r.ranked) longest = std::max(longest, plan.steps.size());
    std::vector<int> stable;
    std::vector<double> margins;
    for (std::size_t i = 0; i < r.ranked.size(); ++i) {
      const bool checked = i < r.stability.size();
      stable.push_back(checked ? 1 : 0);
      for (std::size_t step = 0; step < longest; ++step) {
        margins.push_back(checked && step < r.stability[i].size()
                              ? r.stability[i][step].margin
                              : std::numeric_limits<double>::quiet_NaN());
      }
    }
    Array(ranked, "stable", {k}, stable, H5::PredType::NATIVE_INT);
    Array(ranked, "margins", {k, static_cast<hsize_t>(longest)}, margins,
          H5::PredType::NATIVE_DOUBLE);

    WriteGraph(group, "linear_graph", r.counts.linear_graph, n, true);
    WriteGraph(group, "and_or", r.counts.and_or_graph, n, false);

    H5::Group plan = file_->h5.createGroup("/plan");
    const H5::StrType type = VariableString();
    H5::DataSet text_set = plan.createDataSet("text", type, H5::DataSpace(H5S_SCALAR));
    text_set.write(r.plan_text, type, H5::DataSpace::ALL, H5::DataSpace::ALL,
                   ConversionBuffer(1, sizeof(hvl_t)));
  });
}

void ResultFileWriter::WriteMotions(const MultiMoveResult& motions, int parts,
                                    const std::vector<Vec3>& directions) {
  Guarded(temporary_, "/motions", [&] {
    H5::Group group = file_->h5.createGroup("/motions");
    IntAttribute(group, "found", motions.found);
    IntAttribute(group, "first_removal_moves", motions.first_removal_moves);
    IntAttribute(group, "moves", static_cast<long long>(motions.motions.size()));
    IntAttribute(group, "states", static_cast<long long>(motions.states));
    IntAttribute(group, "optimal", motions.optimal);
    StringAttribute(group, "stopped_by", motions.stopped_by);
    const hsize_t m = motions.motions.size();
    std::vector<std::uint8_t> moving(m * parts, 0), removal;
    std::vector<Vec3> direction;
    std::vector<double> distance;
    for (hsize_t k = 0; k < m; ++k) {
      const Motion& motion = motions.motions[k];
      for (int p : motion.parts) moving[k * parts + p] = 1;
      direction.push_back(directions[motion.direction].normalized());
      distance.push_back(motion.distance);
      removal.push_back(motion.removal);
    }
    Array(group, "parts", {m, static_cast<hsize_t>(parts)}, moving, H5::PredType::NATIVE_UINT8);
    Vectors(group, "direction", direction);
    Array(group, "distance", {m}, distance, H5::PredType::NATIVE_DOUBLE);
    Array(group, "removal", {m}, removal, H5::PredType::NATIVE_UINT8);
  });
}

void ResultFileWriter::WriteTimings(const std::vector<StageTiming>& timings) {
  Guarded(temporary_, "/timings", [&] {
    H5::Group group = file_->h5.createGroup("/timings");
    std::vector<std::string> names;
    std::vector<double> seconds;
    for (const StageTiming& t : timings) {
      names.push_back(t.name);
      seconds.push_back(t.seconds);
    }
    Strings(group, "name", names);
    Array(group, "seconds", {seconds.size()}, seconds, H5::PredType::NATIVE_DOUBLE);
  });
}

void ResultFileWriter::Commit() {
  Guarded(temporary_, "descriptions", [&] { Describe(file_->h5, units_); });
  file_->h5.close();
  file_.reset();
  std::filesystem::rename(temporary_, path_);
  committed_ = true;
}

namespace {

// One row of /assemblies as HDF5 sees it: strings are variable length.
struct PackedRow {
  const char* id;
  const char* input;
  int parts;
  int inferred_fits;
  int feasible;
  const char* count_linear;
  const char* count_trees;
  double log10_count_linear;
  double log10_count_trees;
  int counts_exact;
  double best_cost;  // NaN when there is no plan
  double score;
  double seconds;
  const char* error;
  int first_removal_moves;
};

H5::CompType RowType() {
  const H5::StrType text = VariableString();
  H5::CompType type(sizeof(PackedRow));
  type.insertMember("id", HOFFSET(PackedRow, id), text);
  type.insertMember("input", HOFFSET(PackedRow, input), text);
  type.insertMember("parts", HOFFSET(PackedRow, parts), H5::PredType::NATIVE_INT);
  type.insertMember("inferred_fits", HOFFSET(PackedRow, inferred_fits), H5::PredType::NATIVE_INT);
  type.insertMember("feasible", HOFFSET(PackedRow, feasible), H5::PredType::NATIVE_INT);
  type.insertMember("count_linear", HOFFSET(PackedRow, count_linear), text);
  type.insertMember("count_trees", HOFFSET(PackedRow, count_trees), text);
  type.insertMember("log10_count_linear", HOFFSET(PackedRow, log10_count_linear), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("log10_count_trees", HOFFSET(PackedRow, log10_count_trees), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("counts_exact", HOFFSET(PackedRow, counts_exact), H5::PredType::NATIVE_INT);
  type.insertMember("best_cost", HOFFSET(PackedRow, best_cost), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("score", HOFFSET(PackedRow, score), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("seconds", HOFFSET(PackedRow, seconds), H5::PredType::NATIVE_DOUBLE);
  type.insertMember("error", HOFFSET(PackedRow, error), text);
  type.insertMember("first_removal_moves", HOFFSET(PackedRow, first_removal_moves),
                    H5::PredType::NATIVE_INT);
  return type;
}

}  // namespace

struct BatchFileWriter::File {
  H5::H5File h5;
};

BatchFileWriter::BatchFileWriter(std::filesystem::path path)
    : path_(std::move(path)), temporary_(TemporaryPathFor(path_)), interruptible_(temporary_) {}

BatchFileWriter::~BatchFileWriter() {
  if (finished_) return;
  try {
    file_.reset();
  } catch (...) {
  }
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void BatchFileWriter::Open() {
  if (file_) return;
  H5::Exception::dontPrint();
  try {
    file_ = std::make_unique<File>(
        File{H5::H5File(temporary_.string(), created_ ? H5F_ACC_RDWR : H5F_ACC_TRUNC)});
    created_ = true;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("cannot {} '{}': {}", created_ ? "open" : "create",
                                         temporary_.string(), e.getDetailMsg()));
  }
}

void BatchFileWriter::Suspend() { file_.reset(); }

void BatchFileWriter::AddResult(const std::string& id, const std::filesystem::path& result) {
  if (added_.count(id)) return;
  Open();
  try {
    // Read whole into memory at open: the copy then reads no file piece by piece.
    H5::FileAccPropList whole;
    whole.setCore(1 << 16, /*backing_store=*/false);
    H5::H5File source(result.string(), H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, whole);
    if (H5Ocopy(source.getId(), "/", file_->h5.getId(), id.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0) {
      throw std::runtime_error(
          fmt::format("cannot copy '{}' into '{}'", result.string(), temporary_.string()));
    }
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("copying '{}' into '{}' failed: {} ({})", result.string(),
                                         temporary_.string(), e.getDetailMsg(), e.getFuncName()));
  }
  added_.insert(id);
}

void BatchFileWriter::Finish(const std::vector<BatchRow>& rows,
                             const std::vector<std::filesystem::path>& results,
                             const FamilyTable* family) {
  for (std::size_t i = 0; i < rows.size() && i < results.size(); ++i) {
    if (!results[i].empty()) AddResult(rows[i].id, results[i]);
  }
  Open();
  try {
    H5::H5File& h5 = file_->h5;
    {
      H5::Group root = h5.openGroup("/");
      StringAttribute(root, "format", family ? "archimedes-family" : "archimedes-batch");
      IntAttribute(root, "format_version", kResultFormatVersion);
      std::vector<PackedRow> packed;
      for (const BatchRow& r : rows) {
        packed.push_back(PackedRow{
            r.id.c_str(), r.input.c_str(), r.parts, r.inferred_fits, r.feasible ? 1 : 0,
            r.count_linear.c_str(), r.count_trees.c_str(), r.log10_count_linear,
            r.log10_count_trees, r.counts_exact ? 1 : 0, r.best_cost ? *r.best_cost : std::nan(""),
            r.score, r.seconds, r.error.c_str(), r.first_removal_moves});
      }
      const hsize_t dims[1] = {packed.size()};
      const H5::CompType type = RowType();
      H5::DataSet table = h5.createDataSet("/assemblies", type, H5::DataSpace(1, dims));
      if (!packed.empty()) {
        table.write(packed.data(), type, H5::DataSpace::ALL, H5::DataSpace::ALL,
                    ConversionBuffer(packed.size(), 2 * type.getSize()));
      }
      StringAttribute(
          table, "description",
          "per input, in order: id, input, parts, inferred_fits, feasible, count_linear, "
          "count_trees (decimal strings, lower bounds unless counts_exact), log10 of both, "
          "counts_exact, best_cost (NaN without a plan), score (0 to 100), seconds, error "
          "(empty when planned), first_removal_moves (the multi-move level with --motions, "
          "else -1); each planned input's result.h5 is the group /ID");
      StringAttribute(table, "seconds_units", "s");
      if (family) {
        H5::Group group = h5.createGroup("/family");
        StringAttribute(group, "format", "archimedes-family");
        Strings(group, "platform", family->platform);
        std::vector<std::string> ids, sequences;
        for (const BatchRow& r : rows) {
          ids.push_back(r.id);
          sequences.push_back(JoinNames(r.sequence));
        }
        Strings(group, "variant", ids);
        Strings(group, "sequence", sequences);
        Array(group, "divergence", {family->divergence.size()}, family->divergence, H5::PredType::NATIVE_INT);
        Array(group, "cost_change", {family->cost_change.size()}, family->cost_change, H5::PredType::NATIVE_DOUBLE);
        const std::pair<const char*, const char*> described[] = {
            {"platform", "the assembly-order prefix every feasible variant's best plan shares, by part name"},
            {"variant", "per variant, the base first: its id"},
            {"sequence", "per variant: its best plan's parts in assembly order"},
            {"divergence", "per variant: the first step where its plan differs from the base's (-1: the same plan, or no plan)"},
            {"cost_change", "per variant: its best cost minus the base's (NaN when either has no plan)"}};
        for (const auto& [name, description] : described) {
          H5::DataSet set = group.openDataSet(name);
          StringAttribute(set, "description", description);
        }
      }
    }
    file_.reset();
    std::filesystem::rename(temporary_, path_);
    finished_ = true;
  } catch (const H5::Exception& e) {
    throw std::runtime_error(fmt::format("writing '{}' failed: {} ({})", path_.string(),
                                         e.getDetailMsg(), e.getFuncName()));
  }
}

void WriteBatchFile(const std::filesystem::path& path, const std::vector<BatchRow>& rows,
                    const std::vector<std::filesystem::path>& results, const FamilyTable* family) {
  BatchFileWriter writer(path);
  writer.Finish(rows, results, family);
}

ResultSummary ReadResultSummary(const std::filesystem::path& path) {
  H5::Exception::dontPrint();
  ResultSummary out;
  if (!std::filesystem::is_regular_file(path)) throw InputError(path.string(), 0, "no such result file (run archimedes plan first)");
  try {
    H5::H5File file(path.string(), H5F_ACC_RDONLY);
    H5::Group root = file.openGroup("/");
    auto text = [&](const char* name) {
      H5::Attribute a = root.openAttribute(name);
      std::string v;
      a.read(a.getStrType(), v);
      return v;
    };
    if (text("format") != "archimedes-result") throw InputError(path.string(), 0, "not an archimedes result file");
    out.input = text("input");
    out.units = text("units");
    out.parameters = text("parameters");
    H5::DataSet names = file.openDataSet("/parts/name");
    hsize_t n = 0;
    names.getSpace().getSimpleExtentDims(&n);
    std::vector<char*> raw(n);
    if (n) names.read(raw.data(), VariableString());
    for (char* s : raw) {
      out.names.emplace_back(s ? s : "");
      free(s);
    }
    std::vector<double> b(n * 6);
    if (n) file.openDataSet("/parts/bounds").read(b.data(), H5::PredType::NATIVE_DOUBLE);
    for (hsize_t i = 0; i < n; ++i) {
      Bounds box;
      box.min = Vec3(b[6 * i], b[6 * i + 1], b[6 * i + 2]);
      box.max = Vec3(b[6 * i + 3], b[6 * i + 4], b[6 * i + 5]);
      out.bounds.push_back(box);
    }
    if (H5Lexists(file.getId(), "/sequences", H5P_DEFAULT) > 0 &&
        H5Lexists(file.getId(), "/sequences/ranked", H5P_DEFAULT) > 0) {
      H5::DataSet cost = file.openDataSet("/sequences/ranked/cost");
      hsize_t k = 0;
      cost.getSpace().getSimpleExtentDims(&k);
      out.ranked = static_cast<int>(k);
      if (k > 0 && H5Lexists(file.getId(), "/sequences/ranked/stable", H5P_DEFAULT) > 0) {
        std::vector<int> stable(k);
        file.openDataSet("/sequences/ranked/stable").read(stable.data(), H5::PredType::NATIVE_INT);
        out.first_stands = stable.front() == 1;
      }
    }
    // Tool operations (absent from files of older versions: none read).
    if (H5Lexists(file.getId(), "/declarations", H5P_DEFAULT) > 0) {
      H5::DataSet tools = file.openDataSet("/declarations/tool_operations/tool");
      hsize_t k = 0;
      tools.getSpace().getSimpleExtentDims(&k);
      std::vector<char*> tool_names(k);
      if (k) tools.read(tool_names.data(), VariableString());
      std::vector<long long> parts(2 * k);
      std::vector<double> points(3 * k);
      if (k) {
        file.openDataSet("/declarations/tool_operations/parts").read(parts.data(), H5::PredType::NATIVE_LLONG);
        file.openDataSet("/declarations/tool_operations/point").read(points.data(), H5::PredType::NATIVE_DOUBLE);
      }
      for (hsize_t t = 0; t < k; ++t) {
        ResultSummary::ToolOperation op;
        op.tool = tool_names[t] ? tool_names[t] : "";
        free(tool_names[t]);
        op.part_a = static_cast<int>(parts[2 * t]);
        op.part_b = static_cast<int>(parts[2 * t + 1]);
        if (op.part_a < 0 || op.part_b < 0 || op.part_a >= static_cast<int>(n) || op.part_b >= static_cast<int>(n)) {
          throw InputError(path.string(), 0, fmt::format("tool operation {} names a part that is not in /parts", t));
        }
        op.point = Vec3(points[3 * t], points[3 * t + 1], points[3 * t + 2]);
        out.tools.push_back(std::move(op));
      }
    }
  } catch (const H5::Exception& e) {
    throw InputError(path.string(), 0, fmt::format("cannot read the result file: {}", e.getDetailMsg()));
  }
  return out;
}

}  // namespace archimedes
