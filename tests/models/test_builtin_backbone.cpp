// The built-in geometric backbone: voxelisation, descriptors on analytic shapes, the MLP against
// an independent forward pass, the weights file (round trip, corruption, the committed file).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <zlib.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/models/builtin_backbone.hpp"
#include "utto/synth/room.hpp"

namespace utto::models {
namespace {

core::Points3f Rows(std::initializer_list<std::array<float, 3>> rows) {
    core::Points3f p(static_cast<Eigen::Index>(rows.size()), 3);
    Eigen::Index i = 0;
    for (const auto& r : rows) p.row(i++) << r[0], r[1], r[2];
    return p;
}

TEST(Voxelize, HandMadeCase) {
    // Two points share voxel (0,0,0) at 1 m, one is in (1,0,0), one in (-1,0,0).
    const core::Points3f p =
        Rows({{0.2f, 0.2f, 0.2f}, {1.5f, 0.5f, 0.5f}, {0.4f, 0.6f, 0.8f}, {-0.5f, 0.1f, 0.1f}});
    const core::Points3f n = Rows({{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}});
    const VoxelGrid g = Voxelize(p, n, 1.0f);
    ASSERT_EQ(g.NumVoxels(), 3);
    // Ordered by cell: (-1,0,0), (0,0,0), (1,0,0).
    EXPECT_EQ(g.point_voxel, (std::vector<int32_t>{1, 2, 1, 0}));
    EXPECT_EQ(g.counts, (std::vector<int32_t>{1, 2, 1}));
    EXPECT_NEAR(g.centroids(1, 0), 0.3f, 1e-6f);
    EXPECT_NEAR(g.centroids(1, 1), 0.4f, 1e-6f);
    EXPECT_NEAR(g.centroids(1, 2), 0.5f, 1e-6f);
    EXPECT_NEAR(g.normals(1, 1), std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(g.normals(1, 2), std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(g.normals(0, 2), -1.0f, 1e-6f);
    EXPECT_THROW((void)Voxelize(p, n, 0.0f), core::ConfigError);
}

// A plane through the origin with unit normal `nrm`, sampled on a 1 cm grid over 2 m x 2 m.
VoxelGrid PlaneGrid(const Eigen::Vector3f& nrm) {
    const Eigen::Vector3f a = nrm.unitOrthogonal();
    const Eigen::Vector3f b = nrm.cross(a);
    core::Points3f p(40000, 3), n(40000, 3);
    for (int i = 0; i < 200; ++i) {
        for (int j = 0; j < 200; ++j) {
            p.row(i * 200 + j) = ((i - 100) * 0.01f * a + (j - 100) * 0.01f * b).transpose();
            n.row(i * 200 + j) = nrm.transpose();
        }
    }
    return Voxelize(p, n, 0.02f);
}

TEST(Descriptors, PlanesAreFlatWithTheirVerticality) {
    const DescriptorOptions opts;
    for (const Eigen::Vector3f& nrm :
         {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0.6f, 0.0f, 0.8f)}) {
        const VoxelGrid g = PlaneGrid(nrm.normalized());
        const core::MatrixXfR d = ComputeDescriptors(g, opts);
        // A voxel in the middle of the plane, at the 10 cm scale (columns 10..19).
        Eigen::Index mid = 0;
        g.centroids.rowwise().squaredNorm().minCoeff(&mid);
        const int c = kFeaturesPerScale;
        // Axis-aligned cells cut a tilted plane in an elongated patch: l2 / l1 drops below 1.
        const float min_planarity =
            std::abs(nrm.z()) > 0.99f || std::abs(nrm.x()) > 0.99f ? 0.9f : 0.6f;
        EXPECT_GT(d(mid, c + 1), min_planarity) << "planarity, normal " << nrm.transpose();
        EXPECT_GT(d(mid, c + 1), 2.0f * d(mid, c + 0)) << "planarity > linearity";
        EXPECT_LT(d(mid, c + 2), 0.02f) << "scattering";
        EXPECT_NEAR(d(mid, c + 0) + d(mid, c + 1) + d(mid, c + 2), 1.0f, 1e-4f);
        EXPECT_NEAR(d(mid, c + 3), std::abs(nrm.z()), 0.02f) << "PCA-normal |z|";
        EXPECT_NEAR(d(mid, c + 4), std::abs(nrm.z()), 1e-4f) << "mean |n_z|";
        EXPECT_NEAR(d(mid, DescriptorDim(opts) - 4), std::abs(nrm.z()), 1e-4f);
    }
}

TEST(Descriptors, EstimatedNormalsIgnoreTheGridsAndFindThePlane) {
    DescriptorOptions estimated;
    estimated.normals = DescriptorNormals::kEstimated;
    for (const Eigen::Vector3f& nrm :
         {Eigen::Vector3f(0, 0, 1), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0.6f, 0.0f, 0.8f)}) {
        VoxelGrid g = PlaneGrid(nrm.normalized());
        Eigen::Index mid = 0;
        g.centroids.rowwise().squaredNorm().minCoeff(&mid);
        const core::MatrixXfR d = ComputeDescriptors(g, estimated);
        const int c = kFeaturesPerScale;
        EXPECT_NEAR(d(mid, c + 4), std::abs(nrm.z()), 0.02f) << "mean |n_z|";
        EXPECT_NEAR(d(mid, DescriptorDim(estimated) - 4), std::abs(nrm.z()), 0.02f);
        // Whatever normals the grid carries (here: all flipped, then all wrong), the same
        // descriptors.
        g.normals = -g.normals;
        EXPECT_EQ(ComputeDescriptors(g, estimated), d);
        g.normals.rowwise() = Eigen::RowVector3f(0.0f, 1.0f, 0.0f);
        EXPECT_EQ(ComputeDescriptors(g, estimated), d);
    }
    estimated.normal_k = 2;
    EXPECT_THROW(estimated.Validate(), core::ConfigError);
}

TEST(Descriptors, LineIsLinearAndHeightsFollowTheFloor) {
    core::Points3f p(300, 3), n(300, 3);
    for (int i = 0; i < 300; ++i) {
        p.row(i) << 0.01f * float(i), 0.0f, 0.5f + 0.001f * float(i % 3);
        n.row(i) << 0, 0, 1;
    }
    const VoxelGrid g = Voxelize(p, n, 0.02f);
    const core::MatrixXfR d = ComputeDescriptors(g, {});
    const int c = 2 * kFeaturesPerScale;  // 20 cm scale
    EXPECT_GT(d(g.point_voxel[150], c + 0), 0.95f) << "linearity";
    EXPECT_NEAR(EigenFeatures(Eigen::Vector3d(1, 0, 0) * Eigen::RowVector3d(1, 0, 0))(0), 1.0f,
                1e-6f);
    const Eigen::Vector4f plane = EigenFeatures(Eigen::Vector3d(1, 1, 0).asDiagonal());
    EXPECT_NEAR(plane(1), 1.0f, 1e-6f);
    EXPECT_NEAR(plane(3), 1.0f, 1e-6f);
    const Eigen::Vector4f ball = EigenFeatures(Eigen::Matrix3d::Identity());
    EXPECT_NEAR(ball(2), 1.0f, 1e-6f);
}

Mlp RandomMlp(int in, int hidden, int out, uint32_t seed) {
    std::mt19937 gen(seed);
    std::normal_distribution<float> nd(0.0f, 0.5f);
    auto fill = [&](auto& m) {
        for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = nd(gen);
    };
    Mlp m;
    m.input_mean.resize(in);
    m.input_scale.resize(in);
    fill(m.input_mean);
    for (int i = 0; i < in; ++i) m.input_scale(i) = 0.5f + std::abs(nd(gen));
    for (auto [a, b] : {std::pair{in, hidden}, std::pair{hidden, out}}) {
        MlpLayer l{core::MatrixXfR(b, a), Eigen::VectorXf(b)};
        fill(l.weight);
        fill(l.bias);
        m.layers.push_back(l);
    }
    return m;
}

TEST(Mlp, ForwardMatchesAnIndependentLoop) {
    const Mlp m = RandomMlp(5, 7, 3, 11);
    std::mt19937 gen(3);
    std::uniform_real_distribution<float> ud(-2.0f, 2.0f);
    core::MatrixXfR x(2500, 5);  // spans several 1024-row blocks
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = ud(gen);
    const core::MatrixXfR y = m.Forward(x);
    for (Eigen::Index r : {0, 1023, 1024, 2499}) {
        double h[7];
        for (int j = 0; j < 7; ++j) {
            double s = m.layers[0].bias(j);
            for (int k = 0; k < 5; ++k)
                s += double(m.layers[0].weight(j, k)) * (x(r, k) - m.input_mean(k)) *
                     m.input_scale(k);
            h[j] = std::max(0.0, s);
        }
        for (int o = 0; o < 3; ++o) {
            double s = m.layers[1].bias(o);
            for (int j = 0; j < 7; ++j) s += double(m.layers[1].weight(o, j)) * h[j];
            EXPECT_NEAR(y(r, o), s, 1e-4 * (1.0 + std::abs(s)));
        }
    }
}

TEST(BackboneWeights, RoundTripAndCorruption) {
    testing::TempDir dir;
    BackboneWeights w;
    w.radii = {0.1f, 0.3f};
    w.note = "test note";
    w.mlp = RandomMlp(DescriptorDim(DescriptorOptions{w.radii}), 8, 4, 5);
    const std::string path = dir.File("w.bin");
    WriteBackboneWeights(path, w);
    const BackboneWeights r = ReadBackboneWeights(path);
    EXPECT_EQ(r.note, "test note");
    EXPECT_EQ(r.radii, w.radii);
    EXPECT_EQ(r.mlp.layers[1].weight, w.mlp.layers[1].weight);
    EXPECT_EQ(r.mlp.input_scale, w.mlp.input_scale);
    EXPECT_EQ(r.normals, DescriptorNormals::kInput);
    EXPECT_FALSE(r.context);
    w.normals = DescriptorNormals::kEstimated;
    w.context = true;
    WriteBackboneWeights(path, w);
    EXPECT_EQ(ReadBackboneWeights(path).normals, DescriptorNormals::kEstimated);
    EXPECT_TRUE(ReadBackboneWeights(path).context);
    // Earlier versions still read: version 2 (no context field) as no context, version 1 (no
    // normal source either) as input normals.
    const std::string v3 = testing::ReadBytes(path);
    const size_t field = 8 + 4 + 4 + 4 + 4 * w.radii.size();
    auto older = [&](uint32_t version, size_t from, size_t drop) {
        std::string b = v3.substr(0, from) + v3.substr(from + drop, v3.size() - from - drop - 4);
        b[8] = char(version);
        const auto crc = static_cast<uint32_t>(
            crc32(0L, reinterpret_cast<const Bytef*>(b.data()), static_cast<uInt>(b.size())));
        b.append(reinterpret_cast<const char*>(&crc), 4);
        testing::WriteBytes(path, b);
        return ReadBackboneWeights(path);
    };
    const BackboneWeights v2 = older(2, field + 4, 4);
    EXPECT_EQ(v2.normals, DescriptorNormals::kEstimated);
    EXPECT_FALSE(v2.context);
    EXPECT_EQ(v2.note, "test note");
    const BackboneWeights old = older(1, field, 8);
    EXPECT_EQ(old.normals, DescriptorNormals::kInput);
    EXPECT_FALSE(old.context);
    EXPECT_EQ(old.note, "test note");
    EXPECT_EQ(old.mlp.layers[1].weight, w.mlp.layers[1].weight);
    EXPECT_THROW((void)older(kBackboneWeightsVersion + 1, 0, 0), core::FileError);
    WriteBackboneWeights(path, w);
    std::string bytes = testing::ReadBytes(path);
    bytes[bytes.size() / 2] ^= 0x5A;
    testing::WriteBytes(path, bytes);
    EXPECT_THROW((void)ReadBackboneWeights(path), core::FileError);
    testing::WriteBytes(path, bytes.substr(0, 40));
    EXPECT_THROW((void)ReadBackboneWeights(path), core::FileError);
    EXPECT_THROW((void)BuiltinBackbone::Load(dir.File("missing.bin")), core::FileError);
    EXPECT_THROW((void)MakeBackbone("builtin:" + dir.File("missing.bin")), core::FileError);
}

TEST(BuiltinBackbone, CommittedWeightsLoadAndAreDeterministic) {
    const auto bb = MakeBackbone("builtin");
    const BuiltinBackbone direct = BuiltinBackbone::Load(DefaultBuiltinBackboneWeights());
    EXPECT_EQ(direct.weights().mlp.OutputDim(), 256);
    EXPECT_NE(direct.weights().note.find("train-backbone"), std::string::npos);
    EXPECT_NE(direct.weights().note.find("100000"), std::string::npos);
    EXPECT_LE(std::filesystem::file_size(DefaultBuiltinBackboneWeights()), 10u << 20);
    const VoxelGrid g = PlaneGrid(Eigen::Vector3f(0, 0, 1));
    core::Points3f p = g.centroids, n = g.normals;
    const core::MatrixXfR a = bb->Embed(p, n);
    const core::MatrixXfR b = bb->Embed(p, n);
    EXPECT_EQ(a, b);
    ASSERT_EQ(a.rows(), p.rows());
    EXPECT_NEAR(a.row(0).norm(), 1.0f, 1e-4f);
}

TEST(BuiltinBackbone, CommittedWeightsDescribeAMeshAndItsPointCloudAlike) {
    // The committed weights read normals estimated from the positions: a mesh's normals and the
    // arbitrary signs of a point cloud's give the same embeddings.
    const BuiltinBackbone bb = BuiltinBackbone::Load(DefaultBuiltinBackboneWeights());
    ASSERT_EQ(bb.weights().normals, DescriptorNormals::kEstimated);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    core::Points3f p(4000, 3), up(4000, 3), random(4000, 3);
    for (int i = 0; i < 4000; ++i) {
        p.row(i) << 3.0f * u(rng), 2.0f * u(rng), i < 2000 ? 0.0f : 0.9f;
        up.row(i) << 0.0f, 0.0f, 1.0f;
        random.row(i) << u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f;
        random.row(i).normalize();
    }
    EXPECT_EQ(bb.Embed(p, up), bb.Embed(p, random));
}

// Bit for bit the same embeddings whatever the thread count and however TBB splits the work: a
// SynthRooms room's mesh vertices (89k), turned as a TTA view turns it (flat surfaces at generic
// angles, whose estimated normals agree to the last bits, so that an ulp would reorder the
// segmentation graph's weights), embedded on 2, 1 and 4 threads.
TEST(BuiltinBackbone, EmbeddingsDoNotDependOnThreadsOrRuns) {
    const BuiltinBackbone bb = BuiltinBackbone::Load(DefaultBuiltinBackboneWeights());
    synth::RoomOptions o;
    o.seed = 7;
    o.generator = 1;
    o.max_edge_m = 0.05;
    const core::Scene mesh = synth::GenerateRoom(o).mesh;
    const Eigen::Matrix3f turn =
        Eigen::AngleAxisf(0.61f, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    const core::Points3f p = mesh.positions * turn.transpose();
    const core::Points3f n = core::Points3f::Zero(p.rows(), 3);  // the weights estimate normals
    auto on = [&](int threads) {
        tbb::task_arena arena(threads);
        IndexedEmbeddings e;
        arena.execute([&] { e = bb.EmbedIndexed(p, n); });
        return e;
    };
    const IndexedEmbeddings first = on(2);
    ASSERT_GT(first.table.rows(), 50000);
    for (const int threads : {1, 4}) {
        const IndexedEmbeddings again = on(threads);
        EXPECT_EQ(again.index, first.index) << threads << " threads";
        EXPECT_TRUE(again.table == first.table) << threads << " threads";
    }
}

TEST(BuiltinBackbone, IndexedEmbeddingsExpandToEmbed) {
    // Several points per voxel: the table has one row per voxel, the index one entry per point,
    // and expanding it gives Embed's V x d matrix.
    const auto bb = MakeBackbone("builtin");
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    core::Points3f p(3000, 3), n(3000, 3);
    for (int i = 0; i < 3000; ++i) {
        p.row(i) << 2.0f * u(rng), 1.5f * u(rng), 0.02f * u(rng);
        n.row(i) << 0.0f, 0.0f, 1.0f;
    }
    const IndexedEmbeddings e = bb->EmbedIndexed(p, n);
    ASSERT_EQ(e.index.size(), 3000u);
    EXPECT_LT(e.table.rows(), 3000);
    EXPECT_NO_THROW(ValidateEmbeddings(e, 3000, "builtin"));
    EXPECT_EQ(e.Expand(), bb->Embed(p, n));
    IndexedEmbeddings broken = e;
    broken.index[7] = static_cast<int32_t>(e.table.rows());
    EXPECT_THROW(ValidateEmbeddings(broken, 3000, "builtin"), core::Error);
    EXPECT_THROW(ValidateEmbeddings(e, 2999, "builtin"), core::Error);
    broken = e;
    broken.table(1, 3) = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(ValidateEmbeddings(broken, 3000, "builtin"), core::Error);
}

}  // namespace
}  // namespace utto::models
