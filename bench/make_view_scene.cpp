// Writes a segmented run folder of about N vertices for bench/view_page.sh: a wavy 4:3 height
// field (a mesh), ScanNet20 labels in patches, confidence, uncertainty, probs.npy and unary.npy.
// Usage: make_view_scene OUT_DIR [VERTICES]   (default 500000)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "utto/eval/label_set.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: make_view_scene OUT_DIR [VERTICES]\n");
        return 2;
    }
    const std::string out = argv[1];
    const long want = argc > 2 ? std::stol(argv[2]) : 500000;
    const int rows =
        static_cast<int>(std::lround(std::sqrt(static_cast<double>(want) * 3.0 / 4.0)));
    const int cols = static_cast<int>((want + rows - 1) / rows);
    const utto::eval::LabelSet set = utto::eval::BuiltinLabelSet("scannet20");
    const int C = set.NumClasses();
    utto::core::Scene s;
    const int n = rows * cols;
    s.positions.resize(n, 3);
    auto& label = s.scalars["label"];
    auto& confidence = s.scalars["confidence"];
    auto& uncertainty = s.scalars["uncertainty"];
    utto::core::MatrixXfR probs =
        utto::core::MatrixXfR::Constant(n, C, 0.2f / static_cast<float>(C));
    utto::core::MatrixXfR unary = probs;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const int v = r * cols + c;
            const float x = 8.0f * static_cast<float>(c) / static_cast<float>(cols),
                        y = 6.0f * static_cast<float>(r) / static_cast<float>(rows);
            s.positions.row(v) << x, y, 0.4f * std::sin(1.3f * x) * std::cos(0.9f * y);
            const int patch = (static_cast<int>(x / 1.1f) * 7 + static_cast<int>(y / 0.9f) * 3) % C;
            const float u = 0.5f + 0.5f * std::sin(2.1f * x + 1.7f * y);
            label.push_back(set.ids[static_cast<size_t>(patch)]);
            uncertainty.push_back(u);
            confidence.push_back(1.0f - 0.8f * u);
            probs(v, patch) = 0.8f;
            probs(v, (patch + 1) % C) = 0.1f;
            unary(v, u > 0.8f ? (patch + 1) % C : patch) = 0.8f;
        }
    }
    s.faces.resize(2 * static_cast<Eigen::Index>(rows - 1) * (cols - 1), 3);
    Eigen::Index f = 0;
    for (int r = 0; r + 1 < rows; ++r) {
        for (int c = 0; c + 1 < cols; ++c) {
            const int a = r * cols + c, b = a + cols;
            s.faces.row(f++) << a, a + 1, b;
            s.faces.row(f++) << a + 1, b + 1, b;
        }
    }
    std::filesystem::create_directories(out);
    utto::io::WritePly(out + "/labels.ply", s);
    utto::io::WriteNpy(out + "/probs.npy", probs);
    utto::io::WriteNpy(out + "/unary.npy", unary);
    utto::io::WriteJson(
        out + "/run.json",
        {{"labelset", "scannet20"}, {"classes", set.names}, {"class_ids", set.ids}});
    std::printf("%s: %d vertices, %ld triangles\n", out.c_str(), n,
                static_cast<long>(s.faces.rows()));
    return 0;
}
