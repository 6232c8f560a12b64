#include "utto/ground/goals.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <queue>

#include "utto/core/error.hpp"

namespace utto::ground {
namespace {

std::string Metres(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.2f m", v);
    return buf;
}

}  // namespace

StartCell ChooseStart(const NavigationGrid& g, const std::optional<Eigen::Vector2d>& requested,
                      const GroundOptions& o) {
    const GridFrame& f = g.frame;
    StartCell s;
    if (g.CountFree() == 0) {
        s.reason = "the map has no free cell (floor without obstacles, eroded by the robot radius)";
        if (requested) {
            s.given = true;
            s.requested = *requested;
        }
        return s;
    }
    if (requested) {
        s.given = true;
        s.requested = *requested;
        double best = kUnreachable;
        const int reach = static_cast<int>(std::ceil(o.start_snap / f.cell)) + 1;
        const Eigen::Vector2i c = f.CellOf(requested->x(), requested->y());
        for (int j = c.y() - reach; j <= c.y() + reach; ++j) {
            for (int i = c.x() - reach; i <= c.x() + reach; ++i) {
                if (!f.Contains(i, j) || !g.free[static_cast<size_t>(f.Index(i, j))]) continue;
                const double d = (f.Center(i, j) - *requested).norm();
                if (d < best) {
                    best = d;
                    s.cell = f.Index(i, j);
                }
            }
        }
        if (s.cell < 0 || best > o.start_snap) {
            s.cell = -1;
            s.reason = "no free cell within " + Metres(o.start_snap) + " of the start";
            return s;
        }
        s.snapped_m = best;
        s.reason = best > 0.5 * f.cell * std::sqrt(2.0)
                       ? "the nearest free cell, " + Metres(best) + " from the start"
                       : "the start's cell";
        return s;
    }
    cv::Mat labels, stats, centroids;
    const cv::Mat mask(f.height, f.width, CV_8U, const_cast<uint8_t*>(g.free.data()));
    const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    int largest = 1;
    for (int c = 2; c < count; ++c) {
        if (stats.at<int>(c, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA))
            largest = c;
    }
    const Eigen::Vector2d centre =
        f.Center(0, 0) + f.cell * Eigen::Vector2d(centroids.at<double>(largest, 0),
                                                  centroids.at<double>(largest, 1));
    double best = kUnreachable;
    const auto* lab = labels.ptr<int32_t>(0);
    for (int64_t c = 0; c < f.Size(); ++c) {
        if (lab[c] != largest) continue;
        const double d = (f.Center(c) - centre).squaredNorm();
        if (d < best) {
            best = d;
            s.cell = c;
        }
    }
    s.requested = f.Center(s.cell);
    s.reason = "the largest free region's cell nearest its centroid";
    return s;
}

std::vector<double> PathLengths(const NavigationGrid& g, int64_t start) {
    const GridFrame& f = g.frame;
    std::vector<double> dist(static_cast<size_t>(f.Size()), kUnreachable);
    if (start < 0) return dist;
    if (!g.free[static_cast<size_t>(start)])
        throw core::Error("PathLengths: the start cell is not free");
    using Item = std::pair<double, int64_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    dist[static_cast<size_t>(start)] = 0;
    queue.push({0.0, start});
    const double diag = std::sqrt(2.0) * f.cell;
    auto is_free = [&](int i, int j) {
        return f.Contains(i, j) && g.free[static_cast<size_t>(f.Index(i, j))];
    };
    while (!queue.empty()) {
        const auto [d, c] = queue.top();
        queue.pop();
        if (d > dist[static_cast<size_t>(c)]) continue;
        const int i = static_cast<int>(c % f.width), j = static_cast<int>(c / f.width);
        for (int dj = -1; dj <= 1; ++dj) {
            for (int di = -1; di <= 1; ++di) {
                if ((di == 0 && dj == 0) || !is_free(i + di, j + dj)) continue;
                if (di != 0 && dj != 0 && (!is_free(i + di, j) || !is_free(i, j + dj))) continue;
                const double nd = d + (di != 0 && dj != 0 ? diag : f.cell);
                const auto n = static_cast<size_t>(f.Index(i + di, j + dj));
                if (nd < dist[n]) {
                    dist[n] = nd;
                    queue.push({nd, static_cast<int64_t>(n)});
                }
            }
        }
    }
    return dist;
}

Candidate PlaceGoal(const ClassComponent& k, const NavigationGrid& g,
                    const std::vector<double>& path, const GroundOptions& o) {
    const GridFrame& f = g.frame;
    Candidate cand;
    cand.component = k.id;
    // The component's bounding cells, widened by the standoff.
    int i0 = f.width, j0 = f.height, i1 = -1, j1 = -1;
    for (const int32_t c : k.cells) {
        const int i = c % f.width, j = c / f.width;
        i0 = std::min(i0, i);
        i1 = std::max(i1, i);
        j0 = std::min(j0, j);
        j1 = std::max(j1, j);
    }
    const int m = static_cast<int>(std::ceil(o.standoff_max / f.cell)) + 1;
    i0 = std::max(0, i0 - m);
    j0 = std::max(0, j0 - m);
    i1 = std::min(f.width - 1, i1 + m);
    j1 = std::min(f.height - 1, j1 + m);
    const int w = i1 - i0 + 1, h = j1 - j0 + 1;
    cv::Mat outside(h, w, CV_8U, cv::Scalar(1)), dist;
    for (const int32_t c : k.cells) outside.at<uint8_t>(c / f.width - j0, c % f.width - i0) = 0;
    cv::distanceTransform(outside, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    struct Pick {
        int64_t cell = -1;
        double standoff = 0, path = kUnreachable;
    } reachable, any;
    auto better = [](const Pick& p, double s, double len, int64_t c) {
        if (p.cell < 0) return true;
        if (s != p.standoff) return s < p.standoff;
        if (len != p.path) return len < p.path;
        return c < p.cell;
    };
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const int64_t c = f.Index(i0 + x, j0 + y);
            if (!g.free[static_cast<size_t>(c)]) continue;
            const double s = static_cast<double>(dist.at<float>(y, x)) * f.cell;
            if (s < o.standoff_min - 1e-9 || s > o.standoff_max + 1e-9) continue;
            const double len = path[static_cast<size_t>(c)];
            if (better(any, s, len, c)) any = {c, s, len};
            if (len < kUnreachable && better(reachable, s, len, c)) reachable = {c, s, len};
        }
    }
    const Pick& pick = reachable.cell >= 0 ? reachable : any;
    if (pick.cell < 0) {
        cand.reason = "no free cell within the standoff ring (" + Metres(o.standoff_min) + " to " +
                      Metres(o.standoff_max) + ")";
        return cand;
    }
    Goal goal;
    goal.cell = pick.cell;
    const Eigen::Vector2d p = f.Center(pick.cell);
    goal.x = p.x();
    goal.y = p.y();
    goal.z = g.floor_z;
    goal.yaw = std::atan2(k.centroid.y() - p.y(), k.centroid.x() - p.x());
    goal.standoff_m = pick.standoff;
    cand.goal = goal;
    cand.reachable = reachable.cell >= 0;
    cand.path_length = pick.path;
    if (!cand.reachable)
        cand.reason = "no free cell of the standoff ring is reachable from the start";
    return cand;
}

}  // namespace utto::ground
