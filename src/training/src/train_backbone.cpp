#include "utto/training/train_backbone.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <mutex>
#include <numeric>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/random.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/synth/synth.hpp"
#include "utto/training/backbone_training_data.hpp"

namespace utto::training {
namespace {

// One scene's samples: vertices or 1-2 cm surface samples of the whole room, or (a share
// scan_share of the scenes) surface samples of the part one scan sees, augmented. The scan choice
// draws from its own stream. Every random number is drawn in a statement of its own: as
// arguments of one call or constructor their order would be the compiler's, and the weights would
// depend on it.
TrainingSamples SceneSamples(const TrainBackboneConfig& cfg, uint64_t scene_seed,
                             const models::DescriptorOptions& opts) {
    core::Rng rng(core::Fnv1a64(std::to_string(scene_seed), cfg.seed));
    core::Rng pick(core::Fnv1a64("scan " + std::to_string(scene_seed), cfg.seed));
    const bool vertices = rng.OpenUnit() < 0.35;
    const bool scan = cfg.scan_share > 0.0 && pick.OpenUnit() < cfg.scan_share;
    LabelledPoints pts;
    if (vertices && !scan) {
        pts = RoomVertices(scene_seed, cfg.generator);
    } else {
        const double spacing = 0.01 + 0.01 * rng.OpenUnit(), noise = 0.004 * rng.OpenUnit();
        const uint64_t sample_seed = rng.Next();
        pts = scan ? RoomScanSamples(scene_seed, spacing, noise, sample_seed, cfg.generator)
                   : RoomSurfaceSamples(scene_seed, spacing, noise, sample_seed, cfg.generator);
    }
    Eigen::Vector3d shift;
    shift.x() = 4.0 * rng.OpenUnit() - 2.0;
    shift.y() = 4.0 * rng.OpenUnit() - 2.0;
    shift.z() = 0.2 * rng.OpenUnit() - 0.1;
    const double yaw = 6.283185307179586 * rng.OpenUnit();
    const double scale = 0.9 + 0.2 * rng.OpenUnit();
    Augment(yaw, scale, shift, &pts);
    return DrawSamples(pts, opts, 0.02f, cfg.samples_per_scene, rng.Next());
}

struct Adam {
    core::MatrixXfR m, v;
    void Init(Eigen::Index r, Eigen::Index c) {
        m = core::MatrixXfR::Zero(r, c);
        v = core::MatrixXfR::Zero(r, c);
    }
    void Step(float* w, const core::MatrixXfR& g, float lr, int t) {
        constexpr float b1 = 0.9f, b2 = 0.999f, eps = 1e-8f;
        const float c1 = 1.0f - std::pow(b1, float(t)), c2 = 1.0f - std::pow(b2, float(t));
        for (Eigen::Index i = 0; i < g.size(); ++i) {
            m.data()[i] = b1 * m.data()[i] + (1 - b1) * g.data()[i];
            v.data()[i] = b2 * v.data()[i] + (1 - b2) * g.data()[i] * g.data()[i];
            w[i] -= lr * (m.data()[i] / c1) / (std::sqrt(v.data()[i] / c2) + eps);
        }
    }
};

}  // namespace

void TrainBackboneConfig::Validate() const {
    if (out.empty()) throw core::ConfigError("out: a weights path is required");
    if (scenes < 1 || scenes > 100000) throw core::ConfigError("scenes must be in [1, 100000]");
    if (first_seed < 100000 || first_seed + uint64_t(scenes) - 1 > 199999)
        throw core::ConfigError(
            "first_seed .. first_seed + scenes - 1 must lie in the train split "
            "100000-199999");
    if (generator < 1 || generator > synth::kLatestGenerator)
        throw core::ConfigError("generator must be in [1, " +
                                std::to_string(synth::kLatestGenerator) + "]");
    if (epochs < 1) throw core::ConfigError("epochs must be >= 1");
    if (samples_per_scene < 1) throw core::ConfigError("samples_per_scene must be >= 1");
    if (!(scan_share >= 0.0 && scan_share <= 1.0))
        throw core::ConfigError("scan_share must be in [0, 1]");
    if (!(align_weight >= 0.0)) throw core::ConfigError("align_weight must be >= 0");
    if (normals != "estimated" && normals != "input")
        throw core::ConfigError("normals = " + normals + ": must be estimated or input");
    if (batch < 1) throw core::ConfigError("batch must be >= 1");
    if (!(learning_rate > 0.0)) throw core::ConfigError("learning_rate must be > 0");
    if (!(logit_scale > 0.0 && logit_scale <= 100.0))
        throw core::ConfigError("logit_scale must be in (0, 100]");
    for (int h : hidden) {
        if (h < 1) throw core::ConfigError("hidden widths must be >= 1");
    }
    for (uint64_t s : val_seeds) {
        if (s > 9999) throw core::ConfigError("val_seeds must lie in the validation split 0-9999");
    }
}

TrainBackboneSummary RunTrainBackbone(const TrainBackboneConfig& cfg,
                                      const TrainProgress& progress) {
    cfg.Validate();
    TrainBackboneSummary sum;
    models::DescriptorOptions opts;
    opts.normals = cfg.normals == "input" ? models::DescriptorNormals::kInput
                                          : models::DescriptorNormals::kEstimated;
    opts.context = cfg.context;
    const core::MatrixXfR protos = BuiltinScanNet20Prototypes();  // C x d
    const int C = static_cast<int>(protos.rows());
    core::Stopwatch stage;
    std::vector<TrainingSamples> per(static_cast<size_t>(cfg.scenes));
    std::mutex progress_mutex;
    int64_t scenes_done = 0;
    tbb::parallel_for(0, cfg.scenes, [&](int i) {
        per[size_t(i)] = SceneSamples(cfg, cfg.first_seed + uint64_t(i), opts);
        if (!progress.scenes) return;
        const std::lock_guard<std::mutex> lock(progress_mutex);
        progress.scenes(++scenes_done, cfg.scenes);
    });
    int64_t n = 0;
    for (const auto& s : per) n += s.features.rows();
    const int F = models::DescriptorDim(opts);
    core::MatrixXfR X(n, F);
    std::vector<int> Y;
    Y.reserve(size_t(n));
    int64_t r = 0;
    for (auto& s : per) {
        X.middleRows(r, s.features.rows()) = s.features;
        r += s.features.rows();
        Y.insert(Y.end(), s.label.begin(), s.label.end());
        s = {};
    }
    sum.samples = n;
    sum.data_seconds = stage.Seconds();
    stage.Restart();
    // Standardisation and class weights (inverse square-root frequency, mean 1 over samples).
    models::BackboneWeights w;
    w.radii = opts.radii;
    w.normals = opts.normals;
    w.context = opts.context;
    w.mlp.input_mean = X.colwise().mean().transpose();
    const Eigen::VectorXf var =
        ((X.rowwise() - w.mlp.input_mean.transpose()).array().square().colwise().mean())
            .transpose();
    w.mlp.input_scale = (var.array() + 1e-8f).rsqrt().matrix();
    std::vector<double> freq(size_t(C), 0.0), cw(size_t(C), 0.0);
    for (int y : Y) freq[size_t(y)] += 1.0;
    double norm = 0.0;
    for (int c = 0; c < C; ++c) {
        cw[size_t(c)] = freq[size_t(c)] > 0 ? 1.0 / std::sqrt(freq[size_t(c)]) : 0.0;
        norm += cw[size_t(c)] * freq[size_t(c)];
    }
    for (double& x : cw) x *= double(n) / norm;
    const core::MatrixXfR Xs = (X.rowwise() - w.mlp.input_mean.transpose()).array().rowwise() *
                               w.mlp.input_scale.transpose().array();
    X = core::MatrixXfR();
    // He initialisation from the fixed seed.
    core::Rng rng(cfg.seed * 0x9E3779B97F4A7C15ULL + 7);
    std::vector<int> dims{F};
    dims.insert(dims.end(), cfg.hidden.begin(), cfg.hidden.end());
    dims.push_back(static_cast<int>(protos.cols()));
    const size_t L = dims.size() - 1;
    std::vector<Adam> aw(L), ab(L);
    for (size_t l = 0; l < L; ++l) {
        models::MlpLayer layer{core::MatrixXfR(dims[l + 1], dims[l]),
                               Eigen::VectorXf::Zero(dims[l + 1])};
        const double s = std::sqrt(2.0 / dims[l]);
        for (Eigen::Index i = 0; i < layer.weight.size(); ++i)
            layer.weight.data()[i] = float(s * rng.NormalFromOpenUnits());
        aw[l].Init(dims[l + 1], dims[l]);
        ab[l].Init(1, dims[l + 1]);
        w.mlp.layers.push_back(std::move(layer));
    }
    std::vector<int64_t> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const int64_t steps_per_epoch = (n + cfg.batch - 1) / cfg.batch;
    const double total = double(steps_per_epoch) * cfg.epochs;
    const float s = float(cfg.logit_scale);
    int t = 0;
    for (int e = 0; e < cfg.epochs; ++e) {
        for (int64_t i = n - 1; i > 0; --i)
            std::swap(order[size_t(i)], order[rng.Next() % uint64_t(i + 1)]);
        double loss_sum = 0.0;
        int64_t hits = 0;
        for (int64_t b0 = 0; b0 < n; b0 += cfg.batch) {
            const int64_t B = std::min<int64_t>(cfg.batch, n - b0);
            std::vector<core::MatrixXfR> act(L + 1);
            act[0].resize(B, F);
            for (int64_t k = 0; k < B; ++k) act[0].row(k) = Xs.row(order[size_t(b0 + k)]);
            for (size_t l = 0; l < L; ++l) {
                core::MatrixXfR z = act[l] * w.mlp.layers[l].weight.transpose();
                z.rowwise() += w.mlp.layers[l].bias.transpose();
                act[l + 1] = l + 1 < L ? z.cwiseMax(0.0f) : z;
            }
            const core::MatrixXfR& yv = act[L];
            const Eigen::VectorXf len = yv.rowwise().norm().cwiseMax(1e-6f);
            const core::MatrixXfR u = yv.array().colwise() / len.array();
            core::MatrixXfR logits = (u * protos.transpose()) * s;
            core::MatrixXfR dlog(B, C);
            core::MatrixXfR dalign = core::MatrixXfR::Zero(B, protos.cols());
            double bw = 0.0;
            for (int64_t k = 0; k < B; ++k) {
                const int y = Y[size_t(order[size_t(b0 + k)])];
                const float mx = logits.row(k).maxCoeff();
                Eigen::RowVectorXf p = (logits.row(k).array() - mx).exp();
                const float z = p.sum();
                p /= z;
                Eigen::Index best = 0;
                logits.row(k).maxCoeff(&best);
                hits += best == y ? 1 : 0;
                const double wk = cw[size_t(y)];
                loss_sum += wk * -std::log(std::max(1e-12f, p(y)));
                if (cfg.align_weight > 0.0) {  // + align_weight * (1 - cos(h, t_y))
                    loss_sum += cfg.align_weight * wk * (1.0 - double(u.row(k).dot(protos.row(y))));
                    dalign.row(k) = protos.row(y) * float(-cfg.align_weight * wk);
                }
                bw += wk;
                p(y) -= 1.0f;
                dlog.row(k) = p * float(wk);
            }
            dlog /= float(B);
            const core::MatrixXfR du = (dlog * protos) * s + dalign / float(B);
            const Eigen::VectorXf dot = (du.array() * u.array()).rowwise().sum();
            core::MatrixXfR g =
                ((du - (u.array().colwise() * dot.array()).matrix()).array().colwise() /
                 len.array())
                    .matrix();
            ++t;
            const float lr =
                float(cfg.learning_rate *
                      (0.05 + 0.95 * 0.5 * (1.0 + std::cos(3.141592653589793 * t / total))));
            for (size_t l = L; l-- > 0;) {
                if (l + 1 < L) g = (act[l + 1].array() > 0.0f).select(g, 0.0f);
                const core::MatrixXfR gw = g.transpose() * act[l];
                const core::MatrixXfR gb = g.colwise().sum();
                if (l > 0) g = g * w.mlp.layers[l].weight;
                aw[l].Step(w.mlp.layers[l].weight.data(), gw, lr, t);
                ab[l].Step(w.mlp.layers[l].bias.data(), gb, lr, t);
            }
            (void)bw;
            if (progress.steps) progress.steps(t, steps_per_epoch * cfg.epochs);
        }
        sum.epoch_loss.push_back(loss_sum / double(n));
        sum.epoch_accuracy.push_back(double(hits) / double(n));
    }
    sum.train_seconds = stage.Seconds();
    std::ostringstream note;
    note << "utto built-in backbone weights. Trained by: "
         << (cfg.command_line.empty() ? "utto train-backbone" : cfg.command_line)
         << "\nSynthRooms (generator " << cfg.generator << ") train seeds " << cfg.first_seed << "-"
         << cfg.first_seed + cfg.scenes - 1 << " (in memory; nothing under shared/data), seed "
         << cfg.seed << ", epochs " << cfg.epochs << ", samples " << n << ", logit scale "
         << cfg.logit_scale << ", target: builtin text encoder, ScanNet20 names, CLIP 7 templates"
         << "\nfinal train loss " << sum.epoch_loss.back() << ", train accuracy "
         << sum.epoch_accuracy.back() << ", data " << sum.data_seconds << " s, training "
         << sum.train_seconds << " s";
    w.note = note.str();
    sum.note = w.note;
    const models::BuiltinBackbone bb(w, cfg.out);
    for (uint64_t vs : cfg.val_seeds)
        sum.val_accuracy.push_back(
            BackboneAccuracy(bb, RoomVertices(vs, cfg.generator), protos).accuracy);
    models::WriteBackboneWeights(cfg.out, w);
    return sum;
}

}  // namespace utto::training
