// Scene-adaptive prototypes with the built-in models (not a benchmark, not shipped): on the mesh
// vertices of SynthRooms seeds (identity view), how the backbone's embeddings sit against the text
// prototypes T, and the mIoU of argmax cos(h, T~) with T~_c = norm((1 - eta) t_c + eta mu_c) for
// mu_c from the ground-truth classes (oracle evidence), from the eta = 0 predictions (what UTTO
// has), and from those predictions with the mean embedding taken out. Pooled over the seeds.
//
//   diag_prototypes SEED [SEED ...]            e.g. diag_prototypes 0 1 2 3 4 5 6 7 8 9
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "utto/eval/label_set.hpp"
#include "utto/models/backbone.hpp"
#include "utto/training/backbone_training_data.hpp"
using namespace utto;

namespace {

/// Pooled mIoU over the classes present in the truth or the prediction (ScanNet's convention).
double MeanIou(const std::vector<int>& truth, const std::vector<int>& pred, int classes) {
    std::vector<long> tp(static_cast<size_t>(classes), 0), gt(tp), pr(tp);
    for (size_t i = 0; i < truth.size(); ++i) {
        ++gt[static_cast<size_t>(truth[i])];
        ++pr[static_cast<size_t>(pred[i])];
        if (pred[i] == truth[i]) ++tp[static_cast<size_t>(truth[i])];
    }
    double sum = 0.0;
    int counted = 0;
    for (size_t c = 0; c < tp.size(); ++c) {
        if (gt[c] + pr[c] == 0) continue;
        sum += static_cast<double>(tp[c]) / static_cast<double>(gt[c] + pr[c] - tp[c]);
        ++counted;
    }
    return counted > 0 ? 100.0 * sum / counted : 0.0;
}

std::vector<int> Classify(const Eigen::MatrixXd& h, const Eigen::MatrixXd& prototypes) {
    const Eigen::MatrixXd scores = h * prototypes.transpose();
    std::vector<int> out(static_cast<size_t>(h.rows()));
    for (Eigen::Index v = 0; v < h.rows(); ++v) {
        Eigen::Index best = 0;
        scores.row(v).maxCoeff(&best);
        out[static_cast<size_t>(v)] = static_cast<int>(best);
    }
    return out;
}

/// Normalised class means of the rows of h under `label` (zero rows for absent classes).
Eigen::MatrixXd ClassMeans(const Eigen::MatrixXd& h, const std::vector<int>& label, int classes,
                           bool centred) {
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(classes, h.cols());
    std::vector<long> count(static_cast<size_t>(classes), 0);
    for (Eigen::Index v = 0; v < h.rows(); ++v) {
        sum.row(label[static_cast<size_t>(v)]) += h.row(v);
        ++count[static_cast<size_t>(label[static_cast<size_t>(v)])];
    }
    const Eigen::RowVectorXd mean = h.colwise().mean();
    for (int c = 0; c < classes; ++c) {
        if (count[static_cast<size_t>(c)] == 0) continue;
        sum.row(c) /= static_cast<double>(count[static_cast<size_t>(c)]);
        if (centred) sum.row(c) -= mean;
        sum.row(c).normalize();
    }
    return sum;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: diag_prototypes SEED [SEED ...]\n");
        return 2;
    }
    const auto backbone = models::MakeBackbone("builtin");
    const Eigen::MatrixXd t = training::BuiltinScanNet20Prototypes().cast<double>();
    const int classes = static_cast<int>(t.rows());
    std::vector<Eigen::RowVectorXd> rows;
    std::vector<int> truth;
    for (int a = 1; a < argc; ++a) {
        const training::LabelledPoints p =
            training::RoomVertices(std::strtoull(argv[a], nullptr, 10));
        const core::MatrixXfR h = backbone->Embed(p.positions, p.normals);
        for (Eigen::Index v = 0; v < h.rows(); ++v) {
            if (p.label[static_cast<size_t>(v)] < 0) continue;
            rows.push_back(h.row(v).cast<double>().normalized());
            truth.push_back(p.label[static_cast<size_t>(v)]);
        }
    }
    Eigen::MatrixXd h(static_cast<Eigen::Index>(rows.size()), t.cols());
    for (size_t v = 0; v < rows.size(); ++v) h.row(static_cast<Eigen::Index>(v)) = rows[v];
    const Eigen::MatrixXd mu = ClassMeans(h, truth, classes, false);
    const Eigen::RowVectorXd mean = h.colwise().mean();
    std::printf("%zu vertices; |mean h| = %.3f (1: all embeddings alike)\n", rows.size(),
                mean.norm());
    const auto names = eval::BuiltinLabelSet("scannet20").names;
    std::printf("%-16s %10s %10s\n", "class", "cos(mu,t)", "cos(mu,mean h)");
    for (int c = 0; c < classes; ++c) {
        if (mu.row(c).squaredNorm() == 0.0) continue;
        std::printf("%-16s %10.3f %10.3f\n", names[static_cast<size_t>(c)].c_str(),
                    mu.row(c).dot(t.row(c)), mu.row(c).dot(mean.normalized()));
    }
    const std::vector<int> base = Classify(h, t);
    std::printf("argmax cos(h, T): mIoU %.1f\n", MeanIou(truth, base, classes));
    const Eigen::MatrixXd from_pred = ClassMeans(h, base, classes, false),
                          centred = ClassMeans(h, base, classes, true);
    for (const double eta : {0.1, 0.3, 0.5}) {
        const char* names_of[] = {"ground truth", "predictions", "predictions, centred"};
        const Eigen::MatrixXd* means[] = {&mu, &from_pred, &centred};
        for (int k = 0; k < 3; ++k) {
            Eigen::MatrixXd adapted = t;
            for (int c = 0; c < classes; ++c) {
                if (means[k]->row(c).squaredNorm() > 0.0)
                    adapted.row(c) = ((1.0 - eta) * t.row(c) + eta * means[k]->row(c)).normalized();
            }
            std::printf("eta %.1f, mu from %-22s mIoU %.1f\n", eta, names_of[k],
                        MeanIou(truth, Classify(h, adapted), classes));
        }
    }
    return 0;
}
