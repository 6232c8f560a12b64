#include "utto/ground/grounder.hpp"

#include <algorithm>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"

namespace utto::ground {

Grounder::Grounder(const core::Scene& map, const std::vector<int32_t>& labels,
                   const std::vector<float>& confidence, const GroundOptions& options,
                   const std::optional<Eigen::Vector2d>& start)
    : options_(options) {
    options_.Validate();
    if (map.NumVertices() == 0) throw core::Error("Grounder: the map has no vertices");
    core::Stopwatch watch;
    samples_ = SampleMap(map, labels, confidence, 0.5 * options_.cell);
    timings_.samples_s = watch.Lap();
    floor_ = EstimateFloor(map, options_);
    timings_.floor_s = watch.Lap();
    grid_ = BuildNavigationGrid(samples_, floor_.z, options_);
    timings_.grid_s = watch.Lap();
    start_ = ChooseStart(grid_, start, options_);
    paths_ = PathLengths(grid_, start_.cell);
    timings_.paths_s = watch.Lap();
}

ClassGrounding Grounder::Ground(int32_t label) {
    core::Stopwatch watch;
    ClassGrounding out;
    out.label = label;
    out.mask = ExtractClassComponents(samples_, grid_, label, options_);
    for (const ClassComponent& k : out.mask.kept) {
        Candidate c = PlaceGoal(k, grid_, paths_, options_);
        if (c.goal && !c.reachable && start_.cell < 0) c.reason = "no start: " + start_.reason;
        out.candidates.push_back(std::move(c));
    }
    const auto& kept = out.mask.kept;
    std::stable_sort(out.candidates.begin(), out.candidates.end(),
                     [&](const Candidate& a, const Candidate& b) {
                         const double sa = kept[static_cast<size_t>(a.component - 1)].Score();
                         const double sb = kept[static_cast<size_t>(b.component - 1)].Score();
                         return sa != sb ? sa > sb : a.component < b.component;
                     });
    timings_.classes_s += watch.Lap();
    return out;
}

}  // namespace utto::ground
