// The `utto` Python module (pybind11): NumPy arrays in and out of the same C++ the CLI runs. Large
// inputs (the per-view embeddings) are read in place when they are float32 and C-contiguous, and
// results are arrays over the C++ result's own buffers; the GIL is released while C++ computes.
// Options take the CLI's names and defaults (the same flag definitions parse them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "heap.hpp"
#include "refine_flags.hpp"
#include "utto/core/augmentation.hpp"
#include "utto/core/error.hpp"
#include "utto/core/prototypes.hpp"
#include "utto/core/refine.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/core/version.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/pipelines/evaluate.hpp"
#include "utto/pipelines/fuse2d.hpp"
#include "utto/pipelines/ground.hpp"
#include "utto/pipelines/reconstruct.hpp"
#include "utto/pipelines/segment.hpp"

namespace py = pybind11;
using namespace utto;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<int32_t, py::array::c_style | py::array::forcecast>;

/// A float32 C-contiguous view of `obj`: the array itself when it already is one (no copy), else
/// a converted copy, and its name appended to `converted`.
FloatArray AsFloat(const py::handle& obj, const std::string& name,
                   std::vector<std::string>* converted) {
    const bool in_place =
        py::isinstance<py::array_t<float>>(obj) &&
        (py::array(py::reinterpret_borrow<py::object>(obj)).flags() & py::array::c_style) != 0;
    if (!in_place && converted != nullptr) converted->push_back(name);
    return FloatArray::ensure(obj);
}

/// Rows x `cols` float32 array (cols 0: any); raises ValueError naming `name` otherwise.
FloatArray Matrix(const py::handle& obj, const std::string& name, int64_t cols,
                  std::vector<std::string>* converted) {
    FloatArray a = AsFloat(obj, name, converted);
    if (!a) throw py::value_error(name + ": expected a numeric array");
    if (a.ndim() != 2 || (cols > 0 && a.shape(1) != cols))
        throw py::value_error(name + ": expected shape (V, " +
                              (cols > 0 ? std::to_string(cols) : std::string("d")) + "), got " +
                              std::to_string(a.ndim()) + " dimensions");
    return a;
}

core::Points3f ToPoints(const FloatArray& a) {
    core::Points3f p(a.shape(0), 3);
    std::copy(a.data(), a.data() + a.size(), p.data());
    return p;
}

/// A NumPy array over `data` owned by `owner` (no copy: the array keeps the owner alive).
template <typename T>
py::array View(const T* data, std::vector<py::ssize_t> shape, const py::object& owner) {
    std::vector<py::ssize_t> strides(shape.size());
    py::ssize_t step = sizeof(T);
    for (size_t i = shape.size(); i-- > 0;) {
        strides[i] = step;
        step *= shape[i];
    }
    return py::array(py::dtype::of<T>(), shape, strides, data, owner);
}

/// The CLI's refine flags parsed from keyword arguments (`lambda_g=6` is `--lambda-g 6`): the
/// same names, defaults and checks as `utto refine --help`. Bad names or values raise ValueError.
core::RefineOptions RefineOptionsFrom(const py::kwargs& kwargs) {
    core::RefineOptions o;
    std::string reliability = core::ToString(o.tta.reliability), geo_graph = "knn";
    CLI::App app("refine options");
    app::AddRefineOptions(&app, o, &reliability, &geo_graph);
    std::vector<std::string> args;
    for (const auto& item : kwargs) {
        std::string name = py::str(item.first);
        std::string flag = "--" + name;
        for (char& ch : flag)
            if (ch == '_') ch = '-';
        if (app.get_option_no_throw(flag) == nullptr)
            throw py::value_error("unknown option '" + name +
                                  "' (the flags of `utto refine --help`, "
                                  "with '_' for '-')");
        std::string value;
        if (py::isinstance<py::bool_>(item.second))
            value = item.second.cast<bool>() ? "true" : "false";
        else
            value = py::str(item.second);
        args.push_back(flag);
        args.push_back(value);
    }
    std::reverse(args.begin(), args.end());  // CLI11 takes the arguments last first
    try {
        app.parse(args);
    } catch (const CLI::ParseError& e) {
        throw py::value_error(std::string("refine option: ") + e.what());
    }
    app::ApplyRefineStrings(o, reliability, geo_graph);
    try {
        o.Validate();
    } catch (const core::Error& e) {
        throw py::value_error(e.what());
    }
    return o;
}

/// What `refine` returns: the C++ result, whose arrays are handed out without copies.
struct RefineOutput {
    core::RefineResult r;
    double seconds = 0.0;
    std::vector<std::string> converted;
    std::vector<float> uncertainty;
};

py::dict TimesOf(const RefineOutput& o) {
    py::dict t;
    t["tta"] = o.r.timings.tta_s;
    t["prototypes"] = o.r.timings.prototypes_s;
    t["graphs"] = o.r.timings.graphs_s;
    t["solve"] = o.r.timings.solve_s;
    t["total"] = o.seconds;
    return t;
}

std::shared_ptr<RefineOutput> Refine(const py::object& points, const py::list& view_features,
                                     const py::object& text, const py::object& normals,
                                     const py::object& faces, const py::object& phi,
                                     const py::kwargs& kwargs) {
    const core::RefineOptions options = RefineOptionsFrom(kwargs);
    auto out = std::make_shared<RefineOutput>();
    const FloatArray p = Matrix(points, "points", 3, nullptr);
    const int64_t n = p.shape(0);
    const core::Points3f positions = ToPoints(p);
    core::Points3f nrm;
    if (!normals.is_none()) {
        const FloatArray a = Matrix(normals, "normals", 3, nullptr);
        if (a.shape(0) != n) throw py::value_error("normals: expected one row per point");
        nrm = ToPoints(a);
    }
    core::Faces3i tri;
    if (!faces.is_none()) {
        const IntArray f = IntArray::ensure(faces);
        if (!f || f.ndim() != 2 || f.shape(1) != 3)
            throw py::value_error("faces: expected shape (F, 3) of vertex indices");
        tri.resize(f.shape(0), 3);
        std::copy(f.data(), f.data() + f.size(), tri.data());
        if (tri.size() > 0 && (tri.minCoeff() < 0 || tri.maxCoeff() >= n))
            throw py::value_error("faces: vertex index outside 0.." + std::to_string(n - 1));
    }
    // Text: C x d prototypes, or C x K x d embeddings averaged as the CLI does (PromptEnsemble).
    FloatArray t = AsFloat(text, "text", &out->converted);
    if (!t || (t.ndim() != 2 && t.ndim() != 3))
        throw py::value_error("text: expected C x d or C x K x d text embeddings");
    const int64_t c = t.shape(0), k = t.ndim() == 3 ? t.shape(1) : 1, d = t.shape(t.ndim() - 1);
    // The views: read in place.
    std::vector<FloatArray> keep;
    std::vector<core::FeatureView> views;
    for (size_t m = 0; m < view_features.size(); ++m) {
        const std::string name = "view_features[" + std::to_string(m) + "]";
        keep.push_back(Matrix(view_features[m], name, d, &out->converted));
        if (keep.back().shape(0) != n)
            throw py::value_error(name + ": has " + std::to_string(keep.back().shape(0)) +
                                  " rows for " + std::to_string(n) + " points");
        views.push_back({keep.back().data(), n, d});
    }
    if (views.empty()) throw py::value_error("view_features: at least one view (identity first)");
    core::MatrixXfR phi_matrix;
    if (!phi.is_none()) {
        const FloatArray a = Matrix(phi, "phi", 0, &out->converted);
        if (a.shape(0) != n) throw py::value_error("phi: expected one row per point");
        phi_matrix = Eigen::Map<const core::MatrixXfR>(a.data(), a.shape(0), a.shape(1));
    }
    {
        const py::gil_scoped_release release;
        const core::Stopwatch clock;
        const core::MatrixXfR prototypes = core::PromptEnsemble(t.data(), c, k, d);
        core::RefineInputs in;
        in.positions = &positions;
        in.normals = nrm.rows() > 0 ? &nrm : nullptr;
        in.faces = tri.rows() > 0 ? &tri : nullptr;
        in.views = views;
        in.prototypes = &prototypes;
        in.phi = phi_matrix.rows() > 0 ? &phi_matrix : nullptr;
        out->r = core::Refine(in, options);
        out->seconds = clock.Seconds();
    }
    out->uncertainty.resize(out->r.reliability.size());
    for (size_t i = 0; i < out->uncertainty.size(); ++i)
        out->uncertainty[i] = 1.0f - out->r.reliability[i];
    return out;
}

py::object JsonToPython(const nlohmann::json& j) {
    return py::module_::import("json").attr("loads")(j.dump());
}

/// Runs `f`, turning utto's errors into Python exceptions with the C++ message.
template <typename F>
auto Guard(F&& f) {
    try {
        return f();
    } catch (const core::FileError& e) {
        throw py::value_error(e.what());
    } catch (const core::ConfigError& e) {
        throw py::value_error(e.what());
    } catch (const core::Error& e) {
        throw std::runtime_error(e.what());
    }
}

py::dict PlyToDict(const core::Scene& s) {
    py::dict d;
    d["points"] = py::array_t<float>({s.positions.rows(), Eigen::Index{3}}, s.positions.data());
    if (s.HasNormals())
        d["normals"] = py::array_t<float>({s.normals.rows(), Eigen::Index{3}}, s.normals.data());
    if (s.HasFaces())
        d["faces"] = py::array_t<int32_t>({s.faces.rows(), Eigen::Index{3}}, s.faces.data());
    py::dict scalars;
    for (const auto& [name, values] : s.scalars)
        scalars[py::str(name)] = py::array_t<double>(values.size(), values.data());
    d["scalars"] = scalars;
    return d;
}

}  // namespace

PYBIND11_MODULE(_utto, m) {
    m.doc() = "utto: depth-only open-vocabulary 3D segmentation (UTTO), from Python";
    m.attr("__version__") = core::kVersion;

    py::class_<RefineOutput, std::shared_ptr<RefineOutput>>(
        m, "RefineResult", "UTTO's outputs; the arrays share the C++ result's memory")
        .def_property_readonly(
            "labels",
            [](py::object self) {
                auto& o = self.cast<RefineOutput&>();
                return View(o.r.labels.data(), {static_cast<py::ssize_t>(o.r.labels.size())}, self);
            },
            "argmax of probs: class indices 0..C-1 (int32, V)")
        .def_property_readonly(
            "probs",
            [](py::object self) {
                auto& o = self.cast<RefineOutput&>();
                return View(o.r.probs.data(), {o.r.probs.rows(), o.r.probs.cols()}, self);
            },
            "X*, V x C float32, rows on the simplex")
        .def_property_readonly(
            "unary",
            [](py::object self) {
                auto& o = self.cast<RefineOutput&>();
                return View(o.r.unary.data(), {o.r.unary.rows(), o.r.unary.cols()}, self);
            },
            "Y, the backbone-only prediction from the mean embedding (V x C)")
        .def_property_readonly(
            "adapted_unary",
            [](py::object self) {
                auto& o = self.cast<RefineOutput&>();
                return View(o.r.adapted_unary.data(),
                            {o.r.adapted_unary.rows(), o.r.adapted_unary.cols()}, self);
            },
            "Y~, with the scene-adaptive prototypes (V x C)")
        .def_property_readonly(
            "confidence",
            [](py::object self) {
                auto& o = self.cast<RefineOutput&>();
                return View(o.r.confidence.data(),
                            {static_cast<py::ssize_t>(o.r.confidence.size())}, self);
            },
            "max of each row of probs (V)")
        .def_property_readonly(
            "reliability",
            [](py::object self) {
                auto& o = self.cast<RefineOutput&>();
                return View(o.r.reliability.data(),
                            {static_cast<py::ssize_t>(o.r.reliability.size())}, self);
            },
            "rho (V)")
        .def_property_readonly(
            "uncertainty",
            [](py::object self) {
                auto& o = self.cast<RefineOutput&>();
                return View(o.uncertainty.data(), {static_cast<py::ssize_t>(o.uncertainty.size())},
                            self);
            },
            "u = 1 - rho (V)")
        .def_property_readonly(
            "solver",
            [](const RefineOutput& o) {
                nlohmann::json s = o.r.solve.ToJson();
                s["simplex_deviation"] = o.r.simplex_deviation;
                s["geo_edges"] = o.r.geo_edges;
                s["sem_edges"] = o.r.sem_edges;
                return JsonToPython(s);
            },
            "the CG summary (iterations, residual, termination) and the graphs' edge counts")
        .def_property_readonly("times", &TimesOf, "seconds per stage, and the total in C++")
        .def_property_readonly(
            "converted_inputs", [](const RefineOutput& o) { return o.converted; },
            "inputs that were not float32 C-contiguous and were converted (copied) once");

    m.def(
        "refine",
        [](const py::object& points, const py::list& view_features, const py::object& text,
           const py::object& normals, const py::object& faces, const py::object& phi,
           const py::kwargs& kwargs) {
            return Guard(
                [&] { return Refine(points, view_features, text, normals, faces, phi, kwargs); });
        },
        py::arg("points"), py::arg("view_features"), py::arg("text"),
        py::arg("normals") = py::none(), py::arg("faces") = py::none(), py::arg("phi") = py::none(),
        "UTTO from per-view embeddings (identity view first), as `utto refine`. Options: the flags "
        "of `utto refine --help` with '_' for '-' (lambda_g=6, eta=0.3, ...).");

    py::class_<core::Augmentation>(m, "View", "one test-time augmentation and its geometry")
        .def_readonly("yaw", &core::Augmentation::yaw)
        .def_readonly("scale", &core::Augmentation::scale)
        .def_readonly("flip_x", &core::Augmentation::flip_x)
        .def_property_readonly("matrix",
                               [](const core::Augmentation& a) {
                                   const Eigen::Matrix4d mtx = a.Matrix();
                                   py::array_t<double> out({4, 4});
                                   for (int r = 0; r < 4; ++r)
                                       for (int c = 0; c < 4; ++c) out.mutable_at(r, c) = mtx(r, c);
                                   return out;
                               })
        .def_property_readonly("center", [](const core::Augmentation& a) {
            return std::vector<double>{a.center.x(), a.center.y(), a.center.z()};
        });

    m.def(
        "tta_plan",
        [](const py::object& points, const py::object& normals, int views, uint64_t seed) {
            return Guard([&] {
                const core::Points3f p = ToPoints(Matrix(points, "points", 3, nullptr));
                core::TtaPlanOptions o;
                o.views = views;
                o.seed = seed;
                try {
                    o.Validate();
                } catch (const core::Error& e) {
                    throw py::value_error(e.what());
                }
                core::Scene s;
                s.positions = p;
                if (!normals.is_none())
                    s.normals = ToPoints(Matrix(normals, "normals", 3, nullptr));
                py::list out;
                for (const core::Augmentation& a : core::MakeTtaPlan(o, core::PlanCenter(p))) {
                    const core::Scene v = core::ApplyAugmentation(s, a);
                    py::dict d;
                    d["view"] = py::cast(a);
                    d["matrix"] = py::cast(a).attr("matrix");
                    d["points"] = py::array_t<float>({v.positions.rows(), Eigen::Index{3}},
                                                     v.positions.data());
                    if (v.HasNormals())
                        d["normals"] = py::array_t<float>({v.normals.rows(), Eigen::Index{3}},
                                                          v.normals.data());
                    out.append(d);
                }
                return out;
            });
        },
        py::arg("points"), py::arg("normals") = py::none(), py::arg("views") = 8,
        py::arg("seed") = 0,
        "The M test-time augmentations of `utto tta-plan` (identity first): per view a dict with "
        "'view', its 4x4 'matrix' and the augmented 'points' (and 'normals').");

    m.def(
        "encode_text",
        [](const std::vector<std::string>& classes, const std::string& templates,
           const std::string& encoder, bool prototypes) {
            return Guard([&] {
                const std::vector<std::string> t = models::ResolveTemplates(templates);
                const auto e = models::MakeTextEncoder(encoder)->Encode(classes, t);
                if (prototypes) {
                    const core::MatrixXfR p = e.Prototypes();
                    return py::array_t<float>({p.rows(), p.cols()}, p.data());
                }
                return py::array_t<float>({e.num_classes, e.num_templates, e.Dim()}, e.rows.data());
            });
        },
        py::arg("classes"), py::arg("templates") = "clip80", py::arg("encoder") = "builtin",
        py::arg("prototypes") = false,
        "The text embeddings of `utto encode-text` (C x K x d, unit rows: each class name in each "
        "template), or with prototypes=True the C x d prompt-ensemble prototypes.");

    m.def(
        "evaluate",
        [](const std::string& pred, const std::string& gt, const std::string& labelset,
           const std::string& convention, double max_dist) {
            return Guard([&] {
                pipelines::EvalOptions o;
                o.label_set = labelset;
                o.convention = convention;
                o.transfer.max_distance = max_dist;
                try {
                    o.Validate();
                } catch (const core::Error& e) {
                    throw py::value_error(e.what());
                }
                const eval::LabelSet set = pipelines::ResolveSegmentClasses(labelset);
                pipelines::EvalResult r;
                {
                    const py::gil_scoped_release release;
                    const auto g = pipelines::LoadGroundTruth(gt, set, o);
                    const auto p = pipelines::LoadPrediction(pred, set);
                    r = pipelines::EvaluateLabels(p, g, set, o);
                }
                return JsonToPython(pipelines::MetricsJson(r));
            });
        },
        py::arg("pred"), py::arg("gt"), py::arg("labelset") = "scannet20",
        py::arg("convention") = "scannet", py::arg("max_dist") = 0.05,
        "mIoU, mAcc, per-class figures and the confusion matrix of a prediction file against a "
        "ground truth, as the metrics.json of `utto eval` (without its provenance).");

    m.def(
        "segment",
        [](const std::string& scene, const std::string& out, const std::string& classes,
           bool no_utto, bool as_cloud, const std::string& backbone,
           const std::string& text_encoder) {
            return Guard([&] {
                pipelines::SegmentConfig c;
                c.scene = scene;
                c.out_dir = out;
                c.classes = classes;
                c.no_utto = no_utto;
                c.as_cloud = as_cloud;
                c.backbone = backbone;
                c.text_encoder = text_encoder;
                c.command_line = "utto.segment (Python)";
                const py::gil_scoped_release release;
                const pipelines::SegmentReport r = pipelines::RunSegment(c);
                return r.out_dir;
            });
        },
        py::arg("scene"), py::arg("out"), py::arg("classes") = "scannet20",
        py::arg("no_utto") = false, py::arg("as_cloud") = false, py::arg("backbone") = "builtin",
        py::arg("text_encoder") = "builtin",
        "`utto segment`: writes OUT (labels.ply, probs.npy, run.json, ...) and returns OUT.");

    m.def(
        "reconstruct",
        [](const std::string& input, const std::string& out, bool gt) {
            return Guard([&] {
                pipelines::ReconstructConfig c;
                c.input = input;
                c.out = out;
                c.evaluate_ground_truth = gt;
                c.command_line = "utto.reconstruct (Python)";
                const py::gil_scoped_release release;
                const pipelines::ReconstructSummary s = pipelines::RunReconstruct(c);
                return s.BriefReport();
            });
        },
        py::arg("input"), py::arg("out"), py::arg("gt") = false,
        "`utto reconstruct`: a depth sequence into OUT (mesh.ply, trajectory.txt, run.json); "
        "returns the summary line.");

    m.def(
        "fuse2d",
        [](const std::string& scene, const std::string& frames, const std::string& out,
           const std::string& pixel_labels, const std::string& pixel_features,
           const std::string& classes, const std::string& trajectory,
           const std::string& text_encoder, int border, bool utto) {
            return Guard([&] {
                pipelines::Fuse2dConfig c;
                c.fusion.border = border;
                c.scene = scene;
                c.frames = frames;
                c.out_dir = out;
                c.pixel_labels = pixel_labels;
                c.pixel_features = pixel_features;
                c.classes = classes;
                c.trajectory = trajectory;
                c.text_encoder = text_encoder;
                c.utto = utto;
                c.command_line = "utto.fuse2d (Python)";
                try {
                    c.Validate();
                } catch (const core::Error& e) {
                    throw py::value_error(e.what());
                }
                {
                    const py::gil_scoped_release release;
                    pipelines::RunFuse2d(c);
                }
                return JsonToPython(io::ReadJson(out + "/run.json"));
            });
        },
        py::arg("scene"), py::arg("frames"), py::arg("out"), py::arg("pixel_labels") = "",
        py::arg("pixel_features") = "", py::arg("classes") = "scannet20",
        py::arg("trajectory") = "", py::arg("text_encoder") = "builtin", py::arg("border") = 10,
        py::arg("utto") = false,
        "`utto fuse2d`: 2D label maps ('P/{n}.png') or feature maps ('P/{n}.npy') along a depth "
        "sequence fused onto the scene's vertices, written to OUT; returns its run.json as a "
        "dict.");
    m.def(
        "ground",
        [](const std::string& map, const std::vector<std::string>& queries, const std::string& out,
           const std::string& classes, const std::string& text_encoder) {
            return Guard([&] {
                pipelines::GroundConfig c;
                c.map = map;
                c.queries = queries;
                c.out_dir = out;
                c.classes = classes;
                c.text_encoder = text_encoder;
                c.command_line = "utto.ground (Python)";
                {
                    const py::gil_scoped_release release;
                    pipelines::RunGround(c);
                }
                return JsonToPython(io::ReadJson(out + "/goals.json"));
            });
        },
        py::arg("map"), py::arg("queries"), py::arg("out"), py::arg("classes") = "scannet20",
        py::arg("text_encoder") = "builtin",
        "`utto ground`: goal poses for each query on a labelled map, written to OUT (goals.json, "
        "map.pgm/map.yaml, goals_top.png, run.json); returns goals.json as a dict.");
    m.def(
        "read_ply",
        [](const std::string& path) { return Guard([&] { return PlyToDict(io::ReadPly(path)); }); },
        py::arg("path"),
        "A PLY as a dict: 'points' (V x 3 float32), 'normals', 'faces' (F x 3 int32) when present, "
        "'scalars' (name -> float64 array, e.g. 'label').");
    m.def(
        "write_ply",
        [](const std::string& path, const py::object& points, const py::object& normals,
           const py::object& faces, const py::dict& scalars) {
            Guard([&] {
                core::Scene s;
                s.positions = ToPoints(Matrix(points, "points", 3, nullptr));
                if (!normals.is_none())
                    s.normals = ToPoints(Matrix(normals, "normals", 3, nullptr));
                if (!faces.is_none()) {
                    const IntArray f = IntArray::ensure(faces);
                    if (!f || f.ndim() != 2 || f.shape(1) != 3)
                        throw py::value_error("faces: expected shape (F, 3)");
                    s.faces.resize(f.shape(0), 3);
                    std::copy(f.data(), f.data() + f.size(), s.faces.data());
                }
                for (const auto& item : scalars) {
                    const auto a = py::array_t<double, py::array::forcecast>::ensure(item.second);
                    if (!a || a.ndim() != 1 || a.shape(0) != s.positions.rows())
                        throw py::value_error("scalar " + std::string(py::str(item.first)) +
                                              ": expected one value per point");
                    s.scalars[py::str(item.first)] =
                        std::vector<double>(a.data(), a.data() + a.size());
                }
                io::WritePly(path, s);
                return 0;
            });
        },
        py::arg("path"), py::arg("points"), py::arg("normals") = py::none(),
        py::arg("faces") = py::none(), py::arg("scalars") = py::dict(),
        "Writes a binary PLY as the CLI does (staged and renamed).");
    m.def(
        "configure_heap", [] { app::ConfigureHeap(); },
        "Sets glibc's allocator as the utto binary does: freed memory is kept for reuse (large "
        "blocks "
        "from the heap, trimming only past 2 GiB free), so repeated refinements do not pay for "
        "fresh "
        "pages each time. Process-wide, for the whole Python process; UTTO_HEAP=default makes it a "
        "no-op.");
    m.def(
        "read_npy",
        [](const std::string& path) {
            return Guard([&] {
                std::vector<int64_t> shape;
                std::vector<float> data = io::ReadNpyAsFloat(path, &shape);
                std::vector<py::ssize_t> s(shape.begin(), shape.end());
                py::array_t<float> out(s);
                std::copy(data.begin(), data.end(), out.mutable_data());
                return out;
            });
        },
        py::arg("path"),
        "An .npy file as float32 (any numeric dtype converted), as the CLI reads it.");
}
