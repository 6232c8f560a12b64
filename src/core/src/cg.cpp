#include "utto/core/cg.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "utto/core/error.hpp"

namespace utto::core {
namespace {
constexpr int64_t kBlock = kCgRowBlock;
constexpr int kMaxRestarts =
    3;  // restarts from the true residual before the summary says what is left

int64_t NumBlocks(int64_t rows) { return (rows + kBlock - 1) / kBlock; }

/// Applies f(row_begin, row_end) over fixed row blocks in parallel.
template <typename F>
void ForRowBlocks(int64_t rows, F&& f) {
    tbb::parallel_for(int64_t{0}, NumBlocks(rows),
                      [&](int64_t blk) { f(blk * kBlock, std::min(rows, (blk + 1) * kBlock)); });
}
}  // namespace

const char* ToString(CgTermination t) {
    switch (t) {
        case CgTermination::kConverged:
            return "converged";
        case CgTermination::kMaxIterations:
            return "max_iterations";
        case CgTermination::kBreakdown:
            return "breakdown";
        case CgTermination::kNonFinite:
            return "non_finite";
    }
    return "unknown";
}

void CgOptions::Validate() const {
    if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0)) {
        throw ConfigError("cg.relative_tolerance = " + std::to_string(relative_tolerance) +
                          ": must be in (0, 1)");
    }
    if (max_iterations < 1)
        throw ConfigError("cg.max_iterations = " + std::to_string(max_iterations) +
                          ": must be >= 1");
    if (residual_refresh < 1)
        throw ConfigError("cg.residual_refresh = " + std::to_string(residual_refresh) +
                          ": must be >= 1");
}

nlohmann::json CgOptions::ToJson() const {
    return {{"relative_tolerance", relative_tolerance},
            {"max_iterations", max_iterations},
            {"residual_refresh", residual_refresh}};
}

std::string CgSummary::BriefReport() const {
    std::ostringstream s;
    s << "CG " << ToString(termination) << " after " << iterations
      << " iterations, relative residual " << relative_residual << " (from "
      << initial_relative_residual << "), " << columns_converged << "/" << columns
      << " columns converged";
    if (restarts > 0) s << ", " << restarts << " restart(s) from the true residual";
    if (!message.empty()) s << ": " << message;
    return s.str();
}

nlohmann::json CgSummary::ToJson() const {
    return {{"termination", ToString(termination)},
            {"iterations", iterations},
            {"relative_residual", relative_residual},
            {"initial_relative_residual", initial_relative_residual},
            {"columns", columns},
            {"columns_converged", columns_converged},
            {"restarts", restarts},
            {"report", BriefReport()}};
}

void CgWorkspace::Resize(int64_t rows, int64_t cols) {
    r.resize(rows, cols);  // Eigen reallocates only when the size changes
    q.resize(rows, cols);
}

void BlockOperator::ApplyDotSingle(const MatrixXfR& /*x*/, MatrixXfR& /*y*/,
                                   Eigen::VectorXd& /*dots*/) const {
    throw Error("BlockOperator::ApplyDotSingle is not implemented by this operator");
}

void BlockOperator::ApplyDot(const MatrixXdR& x, MatrixXdR& y, Eigen::VectorXd& dots) const {
    Apply(x, y);
    dots = ColumnDots(x, y);
}

namespace {
/// Sums per-block partial rows (blocks x width) in block order.
Eigen::VectorXd ReduceBlocks(const MatrixXdR& partial) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(partial.cols());
    for (int64_t blk = 0; blk < partial.rows(); ++blk) out += partial.row(blk).transpose();
    return out;
}

/// Jacobi path, one pass: x += alpha p, r -= alpha q; returns [r.r, r.(D^-1 r)] per column.
template <typename P, typename Q>
Eigen::VectorXd UpdateAndDots(const double* inv, const Eigen::VectorXd& alpha, MatrixXdR& x,
                              MatrixXdR& r, const P& p, const Q& q) {
    const int64_t n = x.rows(), c = x.cols();
    MatrixXdR partial = MatrixXdR::Zero(NumBlocks(n), 2 * c);
    ForRowBlocks(n, [&](int64_t r0, int64_t r1) {
        double* acc = partial.row(r0 / kBlock).data();
        for (int64_t i = r0; i < r1; ++i) {
            double* xi = x.row(i).data();
            double* ri = r.row(i).data();
            const auto* pi = p.row(i).data();
            const auto* qi = q.row(i).data();
            const double di = inv[i];
            for (int64_t k = 0; k < c; ++k) {
                xi[k] += alpha[k] * static_cast<double>(pi[k]);
                ri[k] -= alpha[k] * static_cast<double>(qi[k]);
                const double rr = ri[k] * ri[k];
                acc[k] += rr;
                acc[c + k] += rr * di;
            }
        }
    });
    return ReduceBlocks(partial);
}

/// Jacobi path: [r.r, r.(D^-1 r)] per column.
Eigen::VectorXd ResidualDots(const double* inv, const MatrixXdR& r) {
    const int64_t n = r.rows(), c = r.cols();
    MatrixXdR partial = MatrixXdR::Zero(NumBlocks(n), 2 * c);
    ForRowBlocks(n, [&](int64_t r0, int64_t r1) {
        double* acc = partial.row(r0 / kBlock).data();
        for (int64_t i = r0; i < r1; ++i) {
            const double* ri = r.row(i).data();
            for (int64_t k = 0; k < c; ++k) {
                acc[k] += ri[k] * ri[k];
                acc[c + k] += ri[k] * ri[k] * inv[i];
            }
        }
    });
    return ReduceBlocks(partial);
}
}  // namespace

Eigen::VectorXd ColumnDots(const MatrixXdR& a, const MatrixXdR& b) {
    const int64_t rows = a.rows(), cols = a.cols();
    MatrixXdR partial = MatrixXdR::Zero(NumBlocks(rows), cols);
    ForRowBlocks(rows, [&](int64_t r0, int64_t r1) {
        auto acc = partial.row(r0 / kBlock);
        for (int64_t i = r0; i < r1; ++i) acc += a.row(i).cwiseProduct(b.row(i));
    });
    Eigen::VectorXd out = Eigen::VectorXd::Zero(cols);
    for (int64_t blk = 0; blk < partial.rows(); ++blk) out += partial.row(blk).transpose();
    return out;
}

CgSummary BlockCg(const BlockOperator& a, const MatrixXdR& b, MatrixXdR& x, CgWorkspace& w,
                  const CgOptions& options) {
    options.Validate();
    const int64_t n = a.Rows(), c = b.cols();
    if (b.rows() != n || x.rows() != n || x.cols() != c)
        throw Error("BlockCg: shapes of A, B and X disagree");
    w.Resize(n, c);
    const double* inv = a.InverseDiagonal();        // Jacobi: z = D^-1 r is never stored
    const bool single = inv && a.HasSingleApply();  // search direction in single precision
    if (!inv) w.z.resize(n, c);
    if (single) {
        w.p_single.resize(n, c);
        w.q_single.resize(n, c);
    } else {
        w.p.resize(n, c);
    }
    CgSummary s;
    s.columns = static_cast<int>(c);

    const Eigen::VectorXd b_norm = ColumnDots(b, b).cwiseSqrt();
    auto true_residual = [&]() {
        a.Apply(x, w.q);
        ForRowBlocks(n, [&](int64_t r0, int64_t r1) {
            w.r.middleRows(r0, r1 - r0) = b.middleRows(r0, r1 - r0) - w.q.middleRows(r0, r1 - r0);
        });
    };
    auto relative = [&](const Eigen::VectorXd& rr) {
        Eigen::VectorXd rel(c);
        for (int64_t j = 0; j < c; ++j)
            rel[j] = b_norm[j] > 0 ? std::sqrt(rr[j]) / b_norm[j] : std::sqrt(rr[j]);
        return rel;
    };
    // r.r and r.z for the current residual.
    Eigen::VectorXd rr(c), rz(c);
    auto residual_dots = [&]() {
        if (inv) {
            const Eigen::VectorXd both = ResidualDots(inv, w.r);
            rr = both.head(c);
            rz = both.tail(c);
        } else {
            rr = ColumnDots(w.r, w.r);
            a.Precondition(w.r, w.z);
            rz = ColumnDots(w.r, w.z);
        }
    };
    // p = z + beta p (beta = 0: p = z).
    auto update_direction = [&](const Eigen::VectorXd& beta) {
        ForRowBlocks(n, [&](int64_t r0, int64_t r1) {
            for (int64_t i = r0; i < r1; ++i) {
                const double* ri = w.r.row(i).data();
                if (single) {
                    float* pi = w.p_single.row(i).data();
                    for (int64_t k = 0; k < c; ++k)
                        pi[k] = static_cast<float>(ri[k] * inv[i] +
                                                   beta[k] * static_cast<double>(pi[k]));
                    continue;
                }
                double* pi = w.p.row(i).data();
                const double* zi = inv ? nullptr : w.z.row(i).data();
                for (int64_t k = 0; k < c; ++k)
                    pi[k] = (inv ? ri[k] * inv[i] : zi[k]) + beta[k] * pi[k];
            }
        });
    };

    true_residual();
    residual_dots();
    Eigen::VectorXd rel = relative(rr);
    s.initial_relative_residual = rel.maxCoeff();
    Eigen::Array<bool, Eigen::Dynamic, 1> active = rel.array() > options.relative_tolerance;
    if (single)
        w.p_single.setZero();
    else
        w.p.setZero();
    update_direction(Eigen::VectorXd::Zero(c));
    Eigen::VectorXd alpha(c), beta(c), pq(c);

    s.termination = CgTermination::kMaxIterations;
    int it = 0;
    auto failed = [&] {
        return s.termination == CgTermination::kNonFinite ||
               s.termination == CgTermination::kBreakdown;
    };
    for (;;) {
        while (active.any()) {
            if (it >= options.max_iterations) break;
            ++it;
            if (single)
                a.ApplyDotSingle(w.p_single, w.q_single, pq);
            else
                a.ApplyDot(w.p, w.q, pq);
            for (int64_t j = 0; j < c; ++j) {
                alpha[j] = 0.0;
                if (!active[j]) continue;
                if (!std::isfinite(pq[j])) {
                    s.termination = CgTermination::kNonFinite;
                    s.message = "p^T A p is not finite in column " + std::to_string(j);
                } else if (pq[j] <= 0.0) {
                    s.termination = CgTermination::kBreakdown;
                    s.message = "p^T A p <= 0 in column " + std::to_string(j) +
                                " (operator not positive definite)";
                } else {
                    alpha[j] = rz[j] / pq[j];
                }
            }
            if (failed()) break;
            const Eigen::VectorXd rz_old = rz;
            if (inv) {
                const Eigen::VectorXd both =
                    single ? UpdateAndDots(inv, alpha, x, w.r, w.p_single, w.q_single)
                           : UpdateAndDots(inv, alpha, x, w.r, w.p, w.q);
                rr = both.head(c);
                rz = both.tail(c);
                if (it % options.residual_refresh == 0) {
                    true_residual();
                    residual_dots();
                }
            } else {
                ForRowBlocks(n, [&](int64_t r0, int64_t r1) {
                    for (int64_t i = r0; i < r1; ++i) {
                        x.row(i) += w.p.row(i).cwiseProduct(alpha.transpose());
                        w.r.row(i) -= w.q.row(i).cwiseProduct(alpha.transpose());
                    }
                });
                if (it % options.residual_refresh == 0) true_residual();
                residual_dots();
            }
            rel = relative(rr);
            for (int64_t j = 0; j < c; ++j)
                active[j] = active[j] && rel[j] > options.relative_tolerance;
            if (!active.any()) break;
            for (int64_t j = 0; j < c; ++j)
                beta[j] = active[j] && rz_old[j] != 0.0 ? rz[j] / rz_old[j] : 0.0;
            update_direction(beta);
        }
        // The recursion says every column has converged (or the iterations ran out): check the true
        // residual in double. Single-precision products can leave the recursive residual slightly
        // optimistic; then CG restarts from the true residual (p = z) for the columns still above.
        true_residual();
        residual_dots();
        rel = relative(rr);
        active = rel.array() > options.relative_tolerance;
        if (failed() || !active.any() || it >= options.max_iterations || s.restarts >= kMaxRestarts)
            break;
        ++s.restarts;
        update_direction(Eigen::VectorXd::Zero(c));
    }
    s.iterations = it;
    s.relative_residual = rel.maxCoeff();
    s.columns_converged =
        static_cast<int>((rel.array() <= options.relative_tolerance * 1.0001).count());
    if (s.termination == CgTermination::kMaxIterations && s.columns_converged == s.columns) {
        s.termination = CgTermination::kConverged;
    }
    if (!std::isfinite(s.relative_residual)) s.termination = CgTermination::kNonFinite;
    return s;
}

}  // namespace utto::core
