// trailercert-sdp's lazily bound BLAS, LAPACK and METIS (tools/trailercert-sdp/lazy_libraries.cpp).
// Each trampoline must forward every argument in order: a dropped or swapped one gives a wrong
// result here, not only on some large problem in the field. Each library must be opened on its
// first use and not before. This test links the trampolines, the static CHOLMOD and nothing
// else of BLAS, LAPACK or METIS, as the tool does.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <suitesparse/cholmod.h>

#include <Eigen/Dense>
#include <complex>
#include <random>
#include <vector>

#ifndef TRAILERCERT_LAZY_BLAS
#error "tests/cli/CMakeLists.txt passes the sonames"
#endif

// The routines as C callers (CHOLMOD) declare them: no hidden character lengths.
extern "C" {
using cd = std::complex<double>;
void dgemm_(const char*, const char*, const int*, const int*, const int*, const double*, const double*, const int*,
            const double*, const int*, const double*, double*, const int*);
void dgemv_(const char*, const int*, const int*, const double*, const double*, const int*, const double*, const int*,
            const double*, double*, const int*);
void dsymv_(const char*, const int*, const double*, const double*, const int*, const double*, const int*,
            const double*, double*, const int*);
void dsyrk_(const char*, const char*, const int*, const int*, const double*, const double*, const int*, const double*,
            double*, const int*);
void dsyr2k_(const char*, const char*, const int*, const int*, const double*, const double*, const int*,
             const double*, const int*, const double*, double*, const int*);
void dtrmm_(const char*, const char*, const char*, const char*, const int*, const int*, const double*, const double*,
            const int*, double*, const int*);
void dtrsm_(const char*, const char*, const char*, const char*, const int*, const int*, const double*, const double*,
            const int*, double*, const int*);
void dtrsv_(const char*, const char*, const char*, const int*, const double*, const int*, double*, const int*);
void zgemm_(const char*, const char*, const int*, const int*, const int*, const cd*, const cd*, const int*, const cd*,
            const int*, const cd*, cd*, const int*);
void zgemv_(const char*, const int*, const int*, const cd*, const cd*, const int*, const cd*, const int*, const cd*,
            cd*, const int*);
void zherk_(const char*, const char*, const int*, const int*, const double*, const cd*, const int*, const double*, cd*,
            const int*);
void ztrsm_(const char*, const char*, const char*, const char*, const int*, const int*, const cd*, const cd*,
            const int*, cd*, const int*);
void ztrsv_(const char*, const char*, const char*, const int*, const cd*, const int*, cd*, const int*);
void dpotrf_(const char*, const int*, double*, const int*, int*);
void dpotri_(const char*, const int*, double*, const int*, int*);
void zpotrf_(const char*, const int*, cd*, const int*, int*);
void dsyevd_(const char*, const char*, const int*, double*, const int*, double*, double*, const int*, int*,
             const int*, int*);
}

namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;

bool loaded(const char* soname) {
  void* handle = dlopen(soname, RTLD_NOW | RTLD_NOLOAD);
  if (handle) dlclose(handle);
  return handle != nullptr;
}

// Seeded random matrices; leading dimensions larger than the row counts, so that a swapped
// dimension argument shows.
MatrixXd random_matrix(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = u(rng);
  return m;
}

MatrixXcd random_complex(int rows, int cols, std::mt19937& rng) {
  return random_matrix(rows, cols, rng).cast<cd>() + cd(0, 1) * random_matrix(rows, cols, rng).cast<cd>();
}

// Entries 0, inc, 2 inc, … (n of them) of v.
VectorXd strided(const VectorXd& v, int n, int inc) {
  VectorXd out(n);
  for (int i = 0; i < n; ++i) out(i) = v(i * inc);
  return out;
}

constexpr double kTol = 1e-12;

// Whether this process has called none of the routines yet: ctest runs each test in a process
// of its own; `--gtest_repeat` or a whole-binary run does not, and then the first-use checks skip.
bool fresh_process() {
  return !loaded(TRAILERCERT_LAZY_BLAS) && !loaded(TRAILERCERT_LAZY_LAPACK) && !loaded(TRAILERCERT_LAZY_METIS);
}

TEST(LazyLibraries, EachLibraryIsOpenedOnItsFirstUseOnly) {
  if (!fresh_process()) GTEST_SKIP() << "a library is loaded already: run this test in a process of its own";
  const int one = 1;
  const double a = 2, b = 3, zero = 0;
  double c = 0;
  dgemm_("N", "N", &one, &one, &one, &a, &a, &one, &b, &one, &zero, &c, &one);
  EXPECT_EQ(c, 12.0);  // α a b = 2 · 2 · 3
  EXPECT_TRUE(loaded(TRAILERCERT_LAZY_BLAS));
  EXPECT_FALSE(loaded(TRAILERCERT_LAZY_METIS));
  double spd = 4;
  int info = -1;
  dpotrf_("L", &one, &spd, &one, &info);
  EXPECT_EQ(info, 0);
  EXPECT_EQ(spd, 2.0);
  EXPECT_TRUE(loaded(TRAILERCERT_LAZY_LAPACK));
  EXPECT_FALSE(loaded(TRAILERCERT_LAZY_METIS));
}

TEST(LazyLibraries, RealBlasForwardsEveryArgument) {
  std::mt19937 rng(7);
  const int m = 5, n = 4, k = 3, ld = 9;
  const double alpha = 0.75, beta = -1.5;
  // C = α Aᵀ B + β C with A k×m, B k×n, stored with leading dimension 9.
  MatrixXd a = random_matrix(ld, m, rng), b = random_matrix(ld, n, rng), c = random_matrix(ld, n, rng);
  MatrixXd expect = alpha * a.topRows(k).transpose() * b.topRows(k) + beta * c.topRows(m);
  dgemm_("T", "N", &m, &n, &k, &alpha, a.data(), &ld, b.data(), &ld, &beta, c.data(), &ld);
  EXPECT_LE((c.topRows(m) - expect).cwiseAbs().maxCoeff(), kTol);

  // y = α Aᵀ x + β y, strides 2 and 3.
  const int incx = 2, incy = 3;
  VectorXd x = VectorXd::LinSpaced(2 * m, -1, 1), y = VectorXd::LinSpaced(3 * n, 2, -2);
  const VectorXd expect_y = alpha * a.topRows(m).transpose() * strided(x, m, incx) + beta * strided(y, n, incy);
  dgemv_("T", &m, &n, &alpha, a.data(), &ld, x.data(), &incx, &beta, y.data(), &incy);
  EXPECT_LE((strided(y, n, incy) - expect_y).cwiseAbs().maxCoeff(), kTol);

  // y = α S x + β y for the symmetric S of which only the upper triangle is read, strides 2 and 3.
  MatrixXd sym = random_matrix(ld, n, rng);
  const MatrixXd upper_s = sym.topRows(n).triangularView<Eigen::Upper>();
  const MatrixXd full_s = upper_s + MatrixXd(upper_s.triangularView<Eigen::StrictlyUpper>()).transpose();
  VectorXd sx = VectorXd::LinSpaced(2 * n, -2, 1), sy = VectorXd::LinSpaced(3 * n, 1, 3);
  const VectorXd expect_sy = alpha * full_s * strided(sx, n, incx) + beta * strided(sy, n, incy);
  dsymv_("U", &n, &alpha, sym.data(), &ld, sx.data(), &incx, &beta, sy.data(), &incy);
  EXPECT_LE((strided(sy, n, incy) - expect_sy).cwiseAbs().maxCoeff(), kTol);

  // Lower triangle of C = α A Aᵀ + β C, A n×k.
  MatrixXd s = random_matrix(ld, n, rng);
  MatrixXd expect_s = alpha * a.topLeftCorner(n, k) * a.topLeftCorner(n, k).transpose() + beta * s.topRows(n);
  dsyrk_("L", "N", &n, &k, &alpha, a.data(), &ld, &beta, s.data(), &ld);
  EXPECT_LE((s.topRows(n) - expect_s).triangularView<Eigen::Lower>().toDenseMatrix().cwiseAbs().maxCoeff(), kTol);

  // X Lᵀ = α B (right side, lower, transposed, non-unit), L n×n well conditioned.
  MatrixXd l = random_matrix(ld, n, rng);
  l.topRows(n).diagonal().array() += 4;
  MatrixXd rhs = random_matrix(ld, n, rng);
  const MatrixXd lower = l.topRows(n).triangularView<Eigen::Lower>();
  const MatrixXd expect_x = alpha * rhs.topRows(m) * lower.transpose().inverse();
  dtrsm_("R", "L", "T", "N", &m, &n, &alpha, l.data(), &ld, rhs.data(), &ld);
  EXPECT_LE((rhs.topRows(m) - expect_x).cwiseAbs().maxCoeff(), 1e-11);

  // Lower triangle of C = α (A Bᵀ + B Aᵀ) + β C, A and B n×k.
  MatrixXd s2 = random_matrix(ld, n, rng);
  const MatrixXd abt = a.topLeftCorner(n, k) * b.topLeftCorner(n, k).transpose();
  const MatrixXd expect_s2 = alpha * (abt + abt.transpose()) + beta * s2.topRows(n);
  dsyr2k_("L", "N", &n, &k, &alpha, a.data(), &ld, b.data(), &ld, &beta, s2.data(), &ld);
  EXPECT_LE((s2.topRows(n) - expect_s2).triangularView<Eigen::Lower>().toDenseMatrix().cwiseAbs().maxCoeff(), kTol);

  // B = α B Uᵀ (right side, upper, transposed, non-unit), B m×n.
  MatrixXd product = random_matrix(ld, n, rng);
  const MatrixXd upper = l.topRows(n).triangularView<Eigen::Upper>();
  const MatrixXd expect_p = alpha * product.topRows(m) * upper.transpose();
  dtrmm_("R", "U", "T", "N", &m, &n, &alpha, l.data(), &ld, product.data(), &ld);
  EXPECT_LE((product.topRows(m) - expect_p).cwiseAbs().maxCoeff(), kTol);

  // U x = b (upper, no transpose, unit diagonal), stride 2.
  VectorXd v = VectorXd::LinSpaced(2 * n, 1, 3);
  MatrixXd unit_upper = l.topRows(n).triangularView<Eigen::StrictlyUpper>();
  unit_upper.diagonal().setOnes();
  const VectorXd expect_v = unit_upper.inverse() * strided(v, n, incx);
  dtrsv_("U", "N", "U", &n, l.data(), &ld, v.data(), &incx);
  EXPECT_LE((strided(v, n, incx) - expect_v).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(LazyLibraries, ComplexBlasForwardsEveryArgument) {
  std::mt19937 rng(11);
  const int m = 4, n = 3, k = 5, ld = 7;
  const cd alpha(0.5, -1), beta(2, 0.25);
  MatrixXcd a = random_complex(ld, k, rng), b = random_complex(ld, k, rng), c = random_complex(ld, n, rng);
  // C = α A Bᴴ + β C, A m×k, B n×k.
  MatrixXcd expect = alpha * a.topRows(m) * b.topRows(n).adjoint() + beta * c.topRows(m);
  zgemm_("N", "C", &m, &n, &k, &alpha, a.data(), &ld, b.data(), &ld, &beta, c.data(), &ld);
  EXPECT_LE((c.topRows(m) - expect).cwiseAbs().maxCoeff(), kTol);

  const int inc = 1;
  VectorXcd x = random_complex(k, 1, rng), y = random_complex(m, 1, rng);
  VectorXcd expect_y = alpha * a.topRows(m) * x + beta * y;
  zgemv_("N", &m, &k, &alpha, a.data(), &ld, x.data(), &inc, &beta, y.data(), &inc);
  EXPECT_LE((y - expect_y).cwiseAbs().maxCoeff(), kTol);

  // Upper triangle of C = r Aᴴ A + s C, A k×n, r and s real.
  const double r = 1.25, s = -0.5;
  MatrixXcd h = random_complex(ld, n, rng);
  MatrixXcd expect_h = r * a.topLeftCorner(k, n).adjoint() * a.topLeftCorner(k, n) + s * h.topRows(n);
  zherk_("U", "C", &n, &k, &r, a.data(), &ld, &s, h.data(), &ld);
  MatrixXcd diff_h = (h.topRows(n) - expect_h).triangularView<Eigen::StrictlyUpper>();
  EXPECT_LE(diff_h.cwiseAbs().maxCoeff(), kTol);
  EXPECT_LE((h.topRows(n) - expect_h).diagonal().real().cwiseAbs().maxCoeff(), kTol);

  MatrixXcd t = random_complex(ld, m, rng);
  t.topRows(m).diagonal().array() += cd(4, 0);
  const MatrixXcd upper = t.topRows(m).triangularView<Eigen::Upper>();
  MatrixXcd rhs = random_complex(ld, n, rng);
  const MatrixXcd expect_x = alpha * upper.adjoint().inverse() * rhs.topRows(m);
  ztrsm_("L", "U", "C", "N", &m, &n, &alpha, t.data(), &ld, rhs.data(), &ld);
  EXPECT_LE((rhs.topRows(m) - expect_x).cwiseAbs().maxCoeff(), 1e-11);

  VectorXcd v = random_complex(m, 1, rng);
  const VectorXcd expect_v = MatrixXcd(t.topRows(m).triangularView<Eigen::Lower>()).transpose().inverse() * v;
  ztrsv_("L", "T", "N", &m, t.data(), &ld, v.data(), &inc);
  EXPECT_LE((v - expect_v).cwiseAbs().maxCoeff(), 1e-11);

  MatrixXcd hpd = a.topRows(m) * a.topRows(m).adjoint() + MatrixXcd::Identity(m, m);
  const MatrixXcd expect_l = hpd.llt().matrixL();
  int info = -1;
  zpotrf_("L", &m, hpd.data(), &m, &info);
  EXPECT_EQ(info, 0);
  EXPECT_LE((MatrixXcd(hpd.triangularView<Eigen::Lower>()) - expect_l).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LazyLibraries, LapackForwardsEveryArgument) {
  std::mt19937 rng(3);
  const int n = 6, ld = 8;
  MatrixXd g = random_matrix(n, n, rng);
  MatrixXd spd = MatrixXd::Zero(ld, n);
  spd.topRows(n) = g * g.transpose() + MatrixXd::Identity(n, n);
  const MatrixXd original = spd.topRows(n);
  int info = -1;
  dpotrf_("L", &n, spd.data(), &ld, &info);
  ASSERT_EQ(info, 0);
  const MatrixXd l = spd.topRows(n).triangularView<Eigen::Lower>();
  EXPECT_LE((l * l.transpose() - original).cwiseAbs().maxCoeff(), 1e-12);
  // The inverse from the factor, in the lower triangle (leading dimension 8 > n).
  MatrixXd inverse = spd;
  dpotri_("L", &n, inverse.data(), &ld, &info);
  ASSERT_EQ(info, 0);
  MatrixXd lower = inverse.topRows(n).triangularView<Eigen::Lower>();
  lower.triangularView<Eigen::StrictlyUpper>() = lower.transpose();
  EXPECT_LE((lower * original - MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-10);

  // Workspace query, then the eigendecomposition.
  MatrixXd vectors = MatrixXd::Zero(ld, n);
  vectors.topRows(n) = original;
  VectorXd values(n);
  double work_size = 0;
  int iwork_size = 0;
  const int query = -1;
  dsyevd_("V", "U", &n, vectors.data(), &ld, values.data(), &work_size, &query, &iwork_size, &query, &info);
  ASSERT_EQ(info, 0);
  const int lwork = static_cast<int>(work_size), liwork = iwork_size;
  std::vector<double> work(lwork);
  std::vector<int> iwork(liwork);
  dsyevd_("V", "U", &n, vectors.data(), &ld, values.data(), work.data(), &lwork, iwork.data(), &liwork, &info);
  ASSERT_EQ(info, 0);
  const VectorXd expect_values = Eigen::SelfAdjointEigenSolver<MatrixXd>(original).eigenvalues();
  EXPECT_LE((values - expect_values).cwiseAbs().maxCoeff(), 1e-11);
  const MatrixXd q = vectors.topRows(n);
  EXPECT_LE((q * values.asDiagonal() * q.transpose() - original).cwiseAbs().maxCoeff(), 1e-11);
}

// METIS through CHOLMOD, which knows METIS's integer width: the nested-dissection ordering of a
// 12×12 grid graph is a permutation, and the vertex separator separates.
TEST(LazyLibraries, MetisForwardsEveryArgument) {
  cholmod_common common;
  cholmod_start(&common);
  const int side = 12, nodes = side * side;
  cholmod_triplet* t = cholmod_allocate_triplet(nodes, nodes, 3 * nodes, 1, CHOLMOD_PATTERN, &common);
  ASSERT_NE(t, nullptr);
  auto* rows = static_cast<int*>(t->i);
  auto* cols = static_cast<int*>(t->j);
  auto add = [&](int i, int j) {
    rows[t->nnz] = i;  // upper triangle: i ≤ j
    cols[t->nnz] = j;
    ++t->nnz;
  };
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      const int v = r * side + c;
      add(v, v);
      if (c + 1 < side) add(v, v + 1);
      if (r + 1 < side) add(v, v + side);
    }
  cholmod_sparse* a = cholmod_triplet_to_sparse(t, 0, &common);
  ASSERT_NE(a, nullptr);
  const bool fresh = fresh_process();

  std::vector<int> perm(nodes, -1);
  ASSERT_TRUE(cholmod_metis(a, nullptr, 0, 0, perm.data(), &common)) << common.status;
  EXPECT_TRUE(loaded(TRAILERCERT_LAZY_METIS));
  if (fresh) {
    EXPECT_FALSE(loaded(TRAILERCERT_LAZY_BLAS)) << "an ordering needs no BLAS";
  }
  std::vector<int> inverse(nodes, -1);
  for (int k = 0; k < nodes; ++k) {
    ASSERT_TRUE(perm[k] >= 0 && perm[k] < nodes);
    ASSERT_EQ(inverse[perm[k]], -1) << "not a permutation";
    inverse[perm[k]] = k;
  }
  // perm, not its inverse (METIS returns both): the order it gives fills less.
  auto factor_entries = [&](std::vector<int>& order) {
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_GIVEN;
    common.postorder = 0;
    cholmod_factor* l = cholmod_analyze_p(a, order.data(), nullptr, 0, &common);
    const double entries = common.lnz;
    cholmod_free_factor(&l, &common);
    return entries;
  };
  EXPECT_LT(factor_entries(perm), 0.8 * factor_entries(inverse));

  std::vector<int> part(nodes, -1);
  const SuiteSparse_long separator = cholmod_bisect(a, nullptr, 0, 1, part.data(), &common);
  ASSERT_GT(separator, 0) << common.status;
  int counts[3] = {0, 0, 0};
  for (int p : part) {
    ASSERT_TRUE(p >= 0 && p <= 2);
    ++counts[p];
  }
  EXPECT_EQ(counts[2], separator);
  EXPECT_GT(counts[0], 0);
  EXPECT_GT(counts[1], 0);
  for (std::size_t e = 0; e < t->nnz; ++e)  // no edge joins the two halves
    EXPECT_NE(part[rows[e]] + part[cols[e]], 1);

  cholmod_free_sparse(&a, &common);
  cholmod_free_triplet(&t, &common);
  cholmod_finish(&common);
}

}  // namespace
