#include "utto/core/consistency_system.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "utto/core/error.hpp"

namespace utto::core {

ConsistencySystem::ConsistencySystem(const std::vector<float>& weights, const SparseGraph& geo,
                                     double lambda_g, const SparseGraph& sem, double lambda_s) {
    const auto n = static_cast<int64_t>(weights.size());
    auto check = [&](const SparseGraph& g, const char* name) {
        if (g.col.empty()) return;
        if (g.num_vertices != n)
            throw Error(std::string("consistency system: the ") + name +
                        " graph has the wrong size");
    };
    check(geo, "geometric");
    check(sem, "feature");
    const bool use_g = !geo.col.empty() && lambda_g > 0.0;
    const bool use_s = !sem.col.empty() && lambda_s > 0.0;
    auto degree = [&](const SparseGraph& g, bool use, size_t v) {
        return use ? g.row_ptr[v + 1] - g.row_ptr[v] : int64_t{0};
    };
    diag_.assign(static_cast<size_t>(n), 0.0);
    weights_.assign(weights.begin(), weights.end());
    // Each row is merged once into a slot of the upper-bound size (both rows), then compacted.
    std::vector<int64_t> slot(static_cast<size_t>(n) + 1, 0);
    for (size_t i = 0; i < static_cast<size_t>(n); ++i)
        slot[i + 1] = slot[i] + degree(geo, use_g, i) + degree(sem, use_s, i);
    std::vector<int32_t> tmp_col(static_cast<size_t>(slot.back()));
    std::vector<float> tmp_val(tmp_col.size());
    std::vector<int64_t> len(static_cast<size_t>(n), 0);
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, static_cast<size_t>(n), 2048),
        [&](const tbb::blocked_range<size_t>& rg) {
            for (size_t i = rg.begin(); i != rg.end(); ++i) {
                // Merge the two sorted rows; an edge of both graphs (columns are unique per graph)
                // sums.
                int64_t a = use_g ? geo.row_ptr[i] : 0, b = use_s ? sem.row_ptr[i] : 0;
                const int64_t ae = use_g ? geo.row_ptr[i + 1] : 0,
                              be = use_s ? sem.row_ptr[i + 1] : 0;
                const auto off = static_cast<size_t>(slot[i]);
                int64_t count = 0;
                double sum = 0.0;
                while (a < ae || b < be) {
                    const int32_t ja = a < ae ? geo.col[static_cast<size_t>(a)] : INT32_MAX;
                    const int32_t jb = b < be ? sem.col[static_cast<size_t>(b)] : INT32_MAX;
                    const int32_t j = std::min(ja, jb);
                    double value = 0.0;
                    if (ja == j) value += lambda_g * geo.weight[static_cast<size_t>(a++)];
                    if (jb == j) value += lambda_s * sem.weight[static_cast<size_t>(b++)];
                    const auto stored = static_cast<float>(-value);
                    tmp_col[off + static_cast<size_t>(count)] = j;
                    tmp_val[off + static_cast<size_t>(count)] = stored;
                    sum -= static_cast<double>(stored);
                    ++count;
                }
                len[i] = count;
                diag_[i] = weights_[i] + sum;
            }
        });
    row_ptr_.assign(static_cast<size_t>(n) + 1, 0);
    for (int64_t i = 0; i < n; ++i)
        row_ptr_[static_cast<size_t>(i) + 1] =
            row_ptr_[static_cast<size_t>(i)] + len[static_cast<size_t>(i)];
    col_.resize(static_cast<size_t>(row_ptr_.back()));
    val_.resize(col_.size());
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, 4096), [&](const tbb::blocked_range<int64_t>& rg) {
            for (int64_t i = rg.begin(); i != rg.end(); ++i) {
                const auto src = static_cast<std::ptrdiff_t>(slot[static_cast<size_t>(i)]),
                           dst = static_cast<std::ptrdiff_t>(row_ptr_[static_cast<size_t>(i)]);
                std::copy_n(tmp_col.begin() + src, len[static_cast<size_t>(i)], col_.begin() + dst);
                std::copy_n(tmp_val.begin() + src, len[static_cast<size_t>(i)], val_.begin() + dst);
            }
        });
    inv_diag_.resize(diag_.size());
    for (size_t i = 0; i < diag_.size(); ++i) inv_diag_[i] = 1.0 / diag_[i];
}

namespace {
// Entries ahead whose x rows are prefetched: graph neighbours are scattered, and on the 2-core VM
// of bench/results a random miss beyond the 1 MB L2 costs 115-160 ns (no usable L3) against ~2.5 ns
// of work per entry. BlockCg at 150k (BM_Solve median): distance 12 0.31 s, 32 0.25 s, 64 0.23 s,
// 96 0.21 s, 160 0.21-0.22 s.
constexpr int kPrefetch = 96;

/// y_i = d_i x_i + sum_e v_e x_{col_e} for rows [r0, r1), and dots += x_i .* y_i. The off-diagonal
/// sum is accumulated in T (single precision for a single-precision x: a quarter faster, and
/// BlockCg checks the true residual in double before it stops); the diagonal term is double. With
/// the column count C known at compile time the row accumulator stays in registers.
template <int C, typename T, typename Y>
void MultiplyRows(int64_t r0, int64_t r1, int64_t c_runtime, const double* diag,
                  const int64_t* row_ptr, const int32_t* col, const float* val, int64_t nnz,
                  const T* x, Y* y, double* dots) {
    const int64_t c = C > 0 ? C : c_runtime;
    std::vector<T> heap_acc(C > 0 ? 0 : static_cast<size_t>(c));
    for (int64_t i = r0; i < r1; ++i) {
        T stack_acc[C > 0 ? C : 1];
        T* acc = C > 0 ? stack_acc : heap_acc.data();
        const T* xi = x + i * c;
        for (int64_t k = 0; k < c; ++k) acc[k] = T(0);
        for (int64_t e = row_ptr[i]; e < row_ptr[i + 1]; ++e) {
            const T* ahead = x + static_cast<int64_t>(col[std::min(e + kPrefetch, nnz - 1)]) * c;
            for (int64_t b = 0; b < c; b += static_cast<int64_t>(64 / sizeof(T)))
                __builtin_prefetch(ahead + b);
            const auto v = static_cast<T>(val[e]);
            const T* xj = x + static_cast<int64_t>(col[e]) * c;
            for (int64_t k = 0; k < c; ++k) acc[k] += v * xj[k];
        }
        for (int64_t k = 0; k < c; ++k) {
            const double yk = diag[i] * static_cast<double>(xi[k]) + static_cast<double>(acc[k]);
            y[i * c + k] = static_cast<Y>(yk);
            if (dots) dots[k] += static_cast<double>(xi[k]) * yk;
        }
    }
}
}  // namespace

template <typename T, typename Y>
void ConsistencySystem::Multiply(const T* x, int64_t c, Y& y, double* dots) const {
    const int64_t n = Rows();
    const auto nnz = static_cast<int64_t>(col_.size());
    const int64_t blocks = (n + kCgRowBlock - 1) / kCgRowBlock;
    MatrixXdR partial;
    if (dots) partial = MatrixXdR::Zero(blocks, c);
    tbb::parallel_for(int64_t{0}, blocks, [&](int64_t blk) {
        const int64_t r0 = blk * kCgRowBlock, r1 = std::min(n, r0 + kCgRowBlock);
        double* acc = dots ? partial.row(blk).data() : nullptr;
        const auto run = [&](auto width) {
            MultiplyRows<decltype(width)::value, T, typename Y::Scalar>(
                r0, r1, c, diag_.data(), row_ptr_.data(), col_.data(), val_.data(), nnz, x,
                y.data(), acc);
        };
        switch (c) {  // common label-set sizes get a register-resident row accumulator
            case 20:
                run(std::integral_constant<int, 20>{});
                break;
            case 21:
                run(std::integral_constant<int, 21>{});
                break;
            case 40:
                run(std::integral_constant<int, 40>{});
                break;
            default:
                run(std::integral_constant<int, 0>{});
                break;
        }
    });
    if (dots) {
        for (int64_t k = 0; k < c; ++k) dots[k] = 0.0;
        for (int64_t blk = 0; blk < blocks; ++blk) {
            for (int64_t k = 0; k < c; ++k) dots[k] += partial(blk, k);
        }
    }
}

void ConsistencySystem::Apply(const MatrixXdR& x, MatrixXdR& y) const {
    Multiply(x.data(), x.cols(), y, nullptr);
}

void ConsistencySystem::ApplyDot(const MatrixXdR& x, MatrixXdR& y, Eigen::VectorXd& dots) const {
    dots.resize(x.cols());
    Multiply(x.data(), x.cols(), y, dots.data());
}

void ConsistencySystem::ApplyDotSingle(const MatrixXfR& x, MatrixXfR& y,
                                       Eigen::VectorXd& dots) const {
    dots.resize(x.cols());
    Multiply(x.data(), x.cols(), y, dots.data());
}

void ConsistencySystem::Precondition(const MatrixXdR& r, MatrixXdR& z) const {
    const int64_t n = Rows(), c = r.cols();
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, 4096),
                      [&](const tbb::blocked_range<int64_t>& rg) {
                          for (int64_t i = rg.begin(); i != rg.end(); ++i) {
                              const double inv = 1.0 / diag_[static_cast<size_t>(i)];
                              for (int64_t k = 0; k < c; ++k) z(i, k) = r(i, k) * inv;
                          }
                      });
}

MatrixXdR ConsistencySystem::RightHandSide(const MatrixXfR& y) const {
    MatrixXdR b(y.rows(), y.cols());
    tbb::parallel_for(int64_t{0}, y.rows(), [&](int64_t i) {
        b.row(i) = weights_[static_cast<size_t>(i)] * y.row(i).cast<double>();
    });
    return b;
}

Eigen::MatrixXd ConsistencySystem::Dense() const {
    const int64_t n = Rows();
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int64_t i = 0; i < n; ++i) {
        a(i, i) = diag_[static_cast<size_t>(i)];
        for (int64_t e = row_ptr_[static_cast<size_t>(i)]; e < row_ptr_[static_cast<size_t>(i) + 1];
             ++e) {
            a(i, col_[static_cast<size_t>(e)]) = static_cast<double>(val_[static_cast<size_t>(e)]);
        }
    }
    return a;
}

}  // namespace utto::core
