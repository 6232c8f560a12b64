// `utto eval` against an independent re-statement of ScanNet's benchmark script
// (BenchmarkScripts/3d_evaluation/evaluate_semantic_label.py): a confusion matrix indexed by raw
// ids, ground truth outside VALID_CLASS_IDS skipped, predictions outside it sent to an UNKNOWN
// column, FN = row sum - TP, FP = column sum over the other valid rows. Random label files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../common/temp_dir.hpp"
#include "utto/eval/io/label_files.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/evaluate.hpp"

namespace utto {
namespace {

struct OracleResult {
    std::vector<double> iou, acc;  // per valid class, NaN when undefined
    double miou_scannet = 0, macc = 0, miou_openscene = 0, macc_openscene = 0;
};

OracleResult Oracle(const std::vector<std::vector<int32_t>>& gts,
                    const std::vector<std::vector<int32_t>>& preds, const std::vector<int>& valid,
                    int max_id) {
    const int unknown = max_id + 1;
    const size_t side = static_cast<size_t>(unknown) + 1;
    std::vector<std::vector<long long>> conf(side, std::vector<long long>(side, 0));
    auto is_valid = [&](int id) {
        for (const int v : valid) {
            if (v == id) return true;
        }
        return false;
    };
    for (size_t s = 0; s < gts.size(); ++s) {
        for (size_t i = 0; i < gts[s].size(); ++i) {
            const int g = gts[s][i];
            int p = preds[s][i];
            if (!is_valid(g)) continue;
            if (!is_valid(p)) p = unknown;
            conf[static_cast<size_t>(g)][static_cast<size_t>(p)] += 1;
        }
    }
    OracleResult r;
    double sum_iou = 0, sum_acc = 0, sum_iou_os = 0;
    int n_iou = 0, n_acc = 0, n_os = 0;
    for (const int l : valid) {
        const auto L = static_cast<size_t>(l);
        const long long tp = conf[L][L];
        long long row = 0;
        for (size_t c = 0; c < side; ++c) row += conf[L][c];
        const long long fn = row - tp;
        long long fp = 0;
        for (const int o : valid) {
            if (o != l) fp += conf[static_cast<size_t>(o)][L];
        }
        const long long denom = tp + fp + fn;
        const double iou =
            denom == 0 ? std::nan("") : static_cast<double>(tp) / static_cast<double>(denom);
        const double acc =
            row == 0 ? std::nan("") : static_cast<double>(tp) / static_cast<double>(row);
        r.iou.push_back(iou);
        r.acc.push_back(acc);
        if (!std::isnan(iou)) sum_iou += iou, ++n_iou;
        if (row > 0) sum_acc += acc, ++n_acc, sum_iou_os += iou, ++n_os;
    }
    r.miou_scannet = sum_iou / n_iou;
    r.macc = sum_acc / n_acc;
    r.miou_openscene = sum_iou_os / n_os;
    r.macc_openscene = r.macc;
    return r;
}

std::vector<int32_t> RandomIds(std::mt19937& rng, size_t n, const std::vector<int>& valid,
                               int max_id, double p_valid) {
    std::uniform_real_distribution<double> u(0, 1);
    std::uniform_int_distribution<size_t> pick(0, valid.size() - 1);
    std::uniform_int_distribution<int> any(0, max_id);
    std::vector<int32_t> ids(n);
    for (auto& id : ids) id = u(rng) < p_valid ? valid[pick(rng)] : any(rng);
    return ids;
}

// Ground truth drawn from the first `gt_classes` evaluated ids (the others are absent from it) and
// predictions from the first `pred_classes` (the rest are never predicted), plus random ids of the
// whole id space (ignored ground truth, predictions outside the label set).
void Check(const std::string& label_set, uint32_t seed, size_t n, size_t gt_classes = 0,
           size_t pred_classes = 0) {
    const eval::LabelSet set = eval::BuiltinLabelSet(label_set);
    std::mt19937 rng(seed);
    testing::TempDir dir;
    const auto first = [&](size_t k) {
        return std::vector<int>(
            set.ids.begin(), set.ids.begin() + static_cast<std::ptrdiff_t>(k ? k : set.ids.size()));
    };
    // A skewed prediction: right with probability 0.4, otherwise random, to get varied IoUs.
    std::vector<int32_t> gt = RandomIds(rng, n, first(gt_classes), set.max_id, 0.85);
    std::vector<int32_t> pred = RandomIds(rng, n, first(pred_classes), set.max_id, 0.9);
    const auto drop_beyond = [&](std::vector<int32_t>& ids, size_t k) {  // the random part must not
        if (k == 0) return;                                              // bring the classes back
        const std::vector<int> excluded(set.ids.begin() + static_cast<std::ptrdiff_t>(k),
                                        set.ids.end());
        for (auto& id : ids) {
            if (std::find(excluded.begin(), excluded.end(), id) != excluded.end()) id = 0;
        }
    };
    drop_beyond(gt, gt_classes);
    std::uniform_real_distribution<double> u(0, 1);
    for (size_t i = 0; i < n; ++i) {
        if (u(rng) < 0.4) pred[i] = gt[i];
    }
    drop_beyond(pred, pred_classes);
    eval::io::WriteLabelText(dir.File("gt.txt"), gt);
    eval::io::WriteLabelText(dir.File("pred.txt"), pred);
    for (const char* convention : {"scannet", "openscene"}) {
        pipelines::EvalOptions o;
        o.label_set = label_set;
        o.convention = convention;
        const std::string out = dir.File(std::string("metrics_") + convention + ".json");
        pipelines::RunEval(dir.File("pred.txt"), dir.File("gt.txt"), o, out);
        const nlohmann::json doc = io::ReadJson(out);
        const OracleResult oracle = Oracle({gt}, {pred}, set.ids, set.max_id);
        const bool scannet = std::string(convention) == "scannet";
        EXPECT_NEAR(doc["miou"].get<double>(),
                    scannet ? oracle.miou_scannet : oracle.miou_openscene, 1e-9);
        EXPECT_NEAR(doc["macc"].get<double>(), oracle.macc, 1e-9);
        ASSERT_EQ(doc["classes"].size(), set.ids.size());
        for (size_t k = 0; k < set.ids.size(); ++k) {
            const auto& c = doc["classes"][k];
            if (std::isnan(oracle.iou[k])) {
                EXPECT_TRUE(c["iou"].is_null()) << set.names[k];
            } else {
                EXPECT_NEAR(c["iou"].get<double>(), oracle.iou[k], 1e-9) << set.names[k];
            }
            if (!std::isnan(oracle.acc[k])) {
                EXPECT_NEAR(c["accuracy"].get<double>(), oracle.acc[k], 1e-9);
            }
        }
        EXPECT_EQ(doc["num_points"].get<size_t>(), n);
        if (gt_classes > 0) {
            EXPECT_NE(oracle.miou_scannet,
                      oracle.miou_openscene);  // the case tells the conventions apart
        }
    }
}

TEST(BenchmarkOracle, ScanNet20RandomFiles) {
    for (uint32_t seed = 1; seed <= 4; ++seed) Check("scannet20", seed, 20000);
}

TEST(BenchmarkOracle, ScanNet40And200AndMatterport21RandomFiles) {
    Check("scannet40", 11, 30000);
    // 50 classes absent from the ground truth but predicted (the conventions differ), 10 of them
    // never predicted either (undefined IoU, left out of both means)
    Check("scannet200", 12, 60000, 150, 190);
    Check("scannet20", 14, 5000, 15, 18);
    Check("matterport21", 13, 20000);
}

TEST(BenchmarkOracle, SplitConfusionIsTheSumOverScenes) {
    const eval::LabelSet set = eval::BuiltinLabelSet("scannet20");
    std::mt19937 rng(99);
    std::vector<std::vector<int32_t>> gts, preds;
    eval::ConfusionMatrix total = eval::ConfusionMatrix::Zero(set.NumClasses());
    for (int s = 0; s < 5; ++s) {
        gts.push_back(
            RandomIds(rng, 3000 + 1000 * static_cast<size_t>(s), set.ids, set.max_id, 0.8));
        preds.push_back(RandomIds(rng, gts.back().size(), set.ids, set.max_id, 0.8));
        total.Add(eval::Accumulate(gts.back(), preds.back(), set));
    }
    const auto m = eval::ComputeMetrics(total, set, eval::Convention::kScanNet);
    const OracleResult oracle = Oracle(gts, preds, set.ids, set.max_id);
    EXPECT_NEAR(m.mean_iou, oracle.miou_scannet, 1e-9);
    EXPECT_NEAR(m.mean_accuracy, oracle.macc, 1e-9);
}

}  // namespace
}  // namespace utto
