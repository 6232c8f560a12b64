#include "utto/training/backbone_training_data.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

#include "utto/core/error.hpp"
#include "utto/core/random.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/synth/scanned_surface.hpp"
#include "utto/synth/synth.hpp"

namespace utto::training {

std::vector<int> ScanNet20IndexTable() {
    std::vector<int> table(41, -1);
    for (size_t c = 0; c < synth::nyu40::kScanNet20.size(); ++c)
        table[size_t(synth::nyu40::kScanNet20[c])] = static_cast<int>(c);
    return table;
}

namespace {

int ClassOf(const std::vector<int>& table, double id) {
    const int i = static_cast<int>(std::lround(id));
    return i >= 0 && i < static_cast<int>(table.size()) ? table[size_t(i)] : -1;
}

synth::Room MakeRoom(uint64_t seed, int generator) {
    synth::RoomOptions ro;
    ro.seed = seed;
    ro.generator = generator;
    return synth::GenerateRoom(ro);
}

}  // namespace

LabelledPoints RoomVertices(uint64_t seed, int generator) {
    const synth::Room room = MakeRoom(seed, generator);
    const std::vector<int> table = ScanNet20IndexTable();
    LabelledPoints p;
    p.positions = room.mesh.positions;
    p.normals = room.mesh.normals;
    const std::vector<double>& lab = room.mesh.scalars.at("label");
    p.label.resize(lab.size());
    for (size_t i = 0; i < lab.size(); ++i) p.label[i] = ClassOf(table, lab[i]);
    return p;
}

LabelledPoints RoomSurfaceSamples(uint64_t seed, double spacing, double noise, uint64_t rng_seed,
                                  int generator) {
    return MeshSurfaceSamples(MakeRoom(seed, generator).mesh, spacing, noise, rng_seed);
}

LabelledPoints RoomScanSamples(uint64_t seed, double spacing, double noise, uint64_t rng_seed,
                               int generator) {
    const synth::Room room = MakeRoom(seed, generator);
    synth::Trajectory scan;
    try {
        scan = synth::MakeTrajectory(room, synth::TrajectoryOptions{}, seed);
    } catch (const core::Error&) {  // no free walk through the room: the whole surface
        return MeshSurfaceSamples(room.mesh, spacing, noise, rng_seed);
    }
    return MeshSurfaceSamples(
        synth::ScannedSurface(room.mesh, scan.poses, render::PinholeIntrinsics{}), spacing, noise,
        rng_seed);
}

LabelledPoints MeshSurfaceSamples(const core::Scene& m, double spacing, double noise,
                                  uint64_t rng_seed) {
    const std::vector<int> table = ScanNet20IndexTable();
    const std::vector<double>& flab = m.face_scalars.at("label");
    core::Rng rng(rng_seed);
    std::vector<Eigen::Vector3f> pos, nrm;
    std::vector<int> lab;
    const double density = 1.0 / (spacing * spacing);
    for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
        const Eigen::Vector3d a = m.positions.row(m.faces(f, 0)).transpose().cast<double>();
        const Eigen::Vector3d b = m.positions.row(m.faces(f, 1)).transpose().cast<double>();
        const Eigen::Vector3d c = m.positions.row(m.faces(f, 2)).transpose().cast<double>();
        const Eigen::Vector3d cr = (b - a).cross(c - a);
        const double area = 0.5 * cr.norm();
        if (!(area > 0.0)) continue;
        const Eigen::Vector3d n = cr.normalized();
        const int count = static_cast<int>(std::floor(area * density + rng.OpenUnit()));
        const int cls = ClassOf(table, flab[size_t(f)]);
        for (int k = 0; k < count; ++k) {
            double u = rng.OpenUnit(), v = rng.OpenUnit();
            if (u + v > 1.0) {
                u = 1.0 - u;
                v = 1.0 - v;
            }
            const Eigen::Vector3d q =
                a + u * (b - a) + v * (c - a) + noise * rng.NormalFromOpenUnits() * n;
            pos.push_back(q.cast<float>());
            nrm.push_back(n.cast<float>());
            lab.push_back(cls);
        }
    }
    LabelledPoints p;
    p.positions.resize(Eigen::Index(pos.size()), 3);
    p.normals.resize(Eigen::Index(pos.size()), 3);
    for (size_t i = 0; i < pos.size(); ++i) {
        p.positions.row(Eigen::Index(i)) = pos[i].transpose();
        p.normals.row(Eigen::Index(i)) = nrm[i].transpose();
    }
    p.label = std::move(lab);
    return p;
}

void Augment(double yaw, double scale, const Eigen::Vector3d& shift, LabelledPoints* points) {
    const Eigen::Matrix3f r =
        Eigen::AngleAxisf(float(yaw), Eigen::Vector3f::UnitZ()).toRotationMatrix();
    const Eigen::RowVector3f t = shift.transpose().cast<float>();
    points->positions = ((points->positions * r.transpose()) * float(scale)).rowwise() + t;
    points->normals = points->normals * r.transpose();
}

TrainingSamples DrawSamples(const LabelledPoints& points, const models::DescriptorOptions& options,
                            float voxel_size, int max_samples, uint64_t rng_seed) {
    const models::VoxelGrid grid = models::Voxelize(points.positions, points.normals, voxel_size);
    const core::MatrixXfR desc = models::ComputeDescriptors(grid, options);
    std::vector<int32_t> labelled;
    for (size_t i = 0; i < points.label.size(); ++i) {
        if (points.label[i] >= 0) labelled.push_back(static_cast<int32_t>(i));
    }
    core::Rng rng(rng_seed);
    const int n = std::min<int>(max_samples, static_cast<int>(labelled.size()));
    for (int k = 0; k < n; ++k) {  // partial Fisher-Yates shuffle
        const size_t j = size_t(k) + size_t(rng.Next() % uint64_t(labelled.size() - size_t(k)));
        std::swap(labelled[size_t(k)], labelled[j]);
    }
    TrainingSamples s;
    s.features.resize(n, desc.cols());
    s.label.resize(size_t(n));
    for (int k = 0; k < n; ++k) {
        const int32_t i = labelled[size_t(k)];
        s.features.row(k) = desc.row(grid.point_voxel[size_t(i)]);
        s.label[size_t(k)] = points.label[size_t(i)];
    }
    return s;
}

PointAccuracy BackboneAccuracy(const models::Backbone& backbone, const LabelledPoints& points,
                               const core::MatrixXfR& prototypes) {
    const core::MatrixXfR e = backbone.Embed(points.positions, points.normals);
    const core::MatrixXfR logits = e * prototypes.transpose();
    const Eigen::Index c = prototypes.rows();
    std::vector<int64_t> hit(size_t(c), 0), tot(size_t(c), 0);
    for (Eigen::Index i = 0; i < logits.rows(); ++i) {
        const int y = points.label[size_t(i)];
        if (y < 0) continue;
        Eigen::Index best = 0;
        logits.row(i).maxCoeff(&best);
        ++tot[size_t(y)];
        hit[size_t(y)] += best == y ? 1 : 0;
    }
    PointAccuracy a;
    int64_t h = 0;
    for (Eigen::Index k = 0; k < c; ++k) {
        h += hit[size_t(k)];
        a.labelled += tot[size_t(k)];
        a.per_class.push_back(tot[size_t(k)] > 0 ? double(hit[size_t(k)]) / double(tot[size_t(k)])
                                                 : std::numeric_limits<double>::quiet_NaN());
    }
    a.accuracy = a.labelled > 0 ? double(h) / double(a.labelled) : 0.0;
    return a;
}

double MeanClassAccuracy(const PointAccuracy& accuracy) {
    double sum = 0.0;
    int present = 0;
    for (double c : accuracy.per_class)
        if (!std::isnan(c)) sum += c, ++present;
    return present > 0 ? sum / present : std::numeric_limits<double>::quiet_NaN();
}

core::MatrixXfR BuiltinScanNet20Prototypes() {
    const eval::LabelSet set = eval::BuiltinLabelSet("scannet20");
    const auto enc = models::MakeTextEncoder("builtin");
    return enc->Encode(set.names, models::ClipSevenTemplates()).Prototypes();
}

}  // namespace utto::training
