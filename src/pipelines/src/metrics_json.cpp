// The metrics document shared by `utto eval`, `utto run` and `utto table`.
#include <cmath>

#include "utto/core/error.hpp"
#include "utto/pipelines/evaluate.hpp"

namespace utto::pipelines {
namespace {

nlohmann::json Fraction(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json MetricsJson(const EvalResult& r) {
    const auto& m = r.metrics;
    const auto& set = r.label_set;
    nlohmann::json classes = nlohmann::json::array();
    for (const auto& c : m.classes) {
        classes.push_back({{"id", c.id},
                           {"name", c.name},
                           {"gt_points", c.gt_points},
                           {"tp", c.tp},
                           {"fp", c.fp},
                           {"fn", c.fn},
                           {"iou", Fraction(c.iou)},
                           {"accuracy", Fraction(c.accuracy)},
                           {"in_mean_iou", c.in_mean_iou},
                           {"in_mean_accuracy", c.in_mean_accuracy}});
    }
    nlohmann::json cols = set.names;
    cols.push_back("(outside label set)");
    cols.push_back("(miss: no prediction within max_dist)");
    nlohmann::json counts = nlohmann::json::array();
    for (int g = 0; g < r.confusion.num_classes; ++g) {
        nlohmann::json row = nlohmann::json::array();
        for (int c = 0; c < r.confusion.Cols(); ++c) row.push_back(r.confusion.At(g, c));
        counts.push_back(std::move(row));
    }
    nlohmann::json palette = nlohmann::json::array();
    for (const auto& c : set.colors) palette.push_back({c[0], c[1], c[2]});
    return {{"label_set",
             {{"name", set.name},
              {"space", eval::IdSpaceName(set.space)},
              {"max_id", set.max_id},
              {"ids", set.ids},
              {"names", set.names},
              {"colors", palette}}},
            {"convention", eval::ConventionName(m.convention)},
            {"miou", Fraction(m.mean_iou)},
            {"macc", Fraction(m.mean_accuracy)},
            {"overall_accuracy", Fraction(m.overall_accuracy)},
            {"num_points", r.gt_points},
            {"num_pred_points", r.pred_points},
            {"num_evaluated", m.evaluated},
            {"num_ignored", m.ignored},
            {"num_outside", m.outside},
            {"num_missed", m.missed},
            {"transfer",
             {{"mode", r.transfer_mode},
              {"missed", r.transfer.missed},
              {"mean_distance", r.transfer.mean_distance},
              {"max_distance", r.transfer.max_distance}}},
            {"classes", classes},
            {"confusion",
             {{"rows", "ground truth, label-set order"},
              {"cols", cols},
              {"counts", counts},
              {"ignored", r.confusion.ignored}}}};
}

StoredConfusion ReadStoredConfusion(const nlohmann::json& doc, const std::string& source) {
    StoredConfusion s;
    try {
        const auto& ls = doc.at("label_set");
        s.label_set.name = ls.at("name").get<std::string>();
        s.label_set.max_id = ls.at("max_id").get<int>();
        s.label_set.ids = ls.at("ids").get<std::vector<int>>();
        s.label_set.names = ls.at("names").get<std::vector<std::string>>();
        s.label_set.colors.assign(s.label_set.ids.size(), {0, 0, 0});
        const std::string space = ls.value("space", "custom");
        s.label_set.space = space == "nyu40"        ? eval::IdSpace::kNyu40
                            : space == "scannet200" ? eval::IdSpace::kScanNet200
                                                    : eval::IdSpace::kCustom;
        const auto& conf = doc.at("confusion");
        const auto rows = conf.at("counts").get<std::vector<std::vector<int64_t>>>();
        const int c = s.label_set.NumClasses();
        s.confusion = eval::ConfusionMatrix::Zero(c);
        s.confusion.ignored = conf.at("ignored").get<int64_t>();
        if (static_cast<int>(rows.size()) != c)
            throw std::runtime_error("confusion rows != classes");
        for (int g = 0; g < c; ++g) {
            if (static_cast<int>(rows[static_cast<size_t>(g)].size()) != c + 2) {
                throw std::runtime_error("confusion row " + std::to_string(g) + " needs " +
                                         std::to_string(c + 2) + " columns");
            }
            for (int k = 0; k < c + 2; ++k) {
                s.confusion.counts[static_cast<size_t>(g) * static_cast<size_t>(c + 2) +
                                   static_cast<size_t>(k)] =
                    rows[static_cast<size_t>(g)][static_cast<size_t>(k)];
            }
        }
    } catch (const std::exception& e) {
        throw core::FileError(source, "confusion",
                              std::string("not a utto metrics document: ") + e.what());
    }
    return s;
}

}  // namespace utto::pipelines
