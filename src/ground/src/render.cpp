#include "utto/ground/render.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

namespace utto::ground {

RgbImage RenderGoalsTop(const NavigationGrid& g, const StartCell& start,
                        const std::vector<DrawnClass>& classes, int size) {
    const GridFrame& f = g.frame;
    const int s = std::clamp(size / std::max({f.width, f.height, 1}), 1, 16);
    cv::Mat img(f.height * s, f.width * s, CV_8UC3);
    auto paint = [&](int64_t cell, const cv::Vec3b& c) {
        const int i = static_cast<int>(cell % f.width), j = static_cast<int>(cell / f.width);
        img(cv::Rect(i * s, (f.height - 1 - j) * s, s, s)) = cv::Scalar(c[0], c[1], c[2]);
    };
    for (int64_t c = 0; c < f.Size(); ++c) {
        const auto k = static_cast<size_t>(c);
        cv::Vec3b col(150, 150, 150);
        if (g.occupied[k])
            col = cv::Vec3b(70, 70, 70);
        else if (g.free[k])
            col = cv::Vec3b(255, 255, 255);
        else if (g.traversable[k])
            col = cv::Vec3b(225, 225, 225);
        else if (g.observed[k])
            col = cv::Vec3b(190, 190, 190);
        paint(c, col);
    }
    for (const DrawnClass& d : classes) {
        for (const ClassComponent& k : d.grounding->mask.kept) {
            for (const int32_t c : k.cells) paint(c, cv::Vec3b(d.color[0], d.color[1], d.color[2]));
        }
    }
    auto pixel = [&](double x, double y) {
        return cv::Point2d((x - f.x0) / f.cell * s, (f.height - (y - f.y0) / f.cell) * s);
    };
    const double arrow = std::max(12.0, 0.4 / f.cell * s);
    const int thick = std::max(1, s / 2);
    const double font = std::max(0.35, 0.12 * s);
    for (const DrawnClass& d : classes) {
        int n = d.first_number;
        for (const Candidate& c : d.grounding->candidates) {
            const int number = n++;
            if (!c.goal) continue;
            const cv::Point2d p = pixel(c.goal->x, c.goal->y);
            const cv::Point2d q =
                p + arrow * cv::Point2d(std::cos(c.goal->yaw), -std::sin(c.goal->yaw));
            const cv::Scalar col = c.reachable ? cv::Scalar(200, 0, 0) : cv::Scalar(230, 140, 0);
            cv::arrowedLine(img, p, q, col, thick, cv::LINE_AA, 0, 0.3);
            cv::circle(img, p, thick + 1, col, cv::FILLED, cv::LINE_AA);
            cv::putText(img, std::to_string(number), p + cv::Point2d(4, -4),
                        cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 0), std::max(1, thick / 2),
                        cv::LINE_AA);
        }
    }
    if (start.cell >= 0) {
        const Eigen::Vector2d c = f.Center(start.cell);
        cv::circle(img, pixel(c.x(), c.y()), std::max(4, 2 * s), cv::Scalar(0, 90, 220), thick,
                   cv::LINE_AA);
    }
    RgbImage out;
    out.width = img.cols;
    out.height = img.rows;
    out.rgb.assign(img.data, img.data + static_cast<size_t>(img.cols) * img.rows * 3);
    return out;
}

}  // namespace utto::ground
