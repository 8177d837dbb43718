// dense_lapack.hpp through the Fortran interfaces of BLAS and LAPACK.
#include "dense_lapack.hpp"

#include <cstddef>
#include <stdexcept>
#include <vector>

// The Fortran symbols, with the hidden lengths gfortran passes for character arguments.
extern "C" {
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc, std::size_t transa_len, std::size_t transb_len);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* beta, double* c, const int* ldc, std::size_t uplo_len, std::size_t trans_len);
void dsyr2k_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
             const int* lda, const double* b, const int* ldb, const double* beta, double* c, const int* ldc,
             std::size_t uplo_len, std::size_t trans_len);
void dtrmm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb, std::size_t side_len,
            std::size_t uplo_len, std::size_t transa_len, std::size_t diag_len);
void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a, const int* lda,
            double* x, const int* incx, std::size_t uplo_len, std::size_t trans_len, std::size_t diag_len);
void dsymv_(const char* uplo, const int* n, const double* alpha, const double* a, const int* lda, const double* x,
            const int* incx, const double* beta, double* y, const int* incy, std::size_t uplo_len);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb, std::size_t side_len,
            std::size_t uplo_len, std::size_t transa_len, std::size_t diag_len);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t uplo_len);
void dpotri_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t uplo_len);
void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w, double* work,
             const int* lwork, int* iwork, const int* liwork, int* info, std::size_t jobz_len,
             std::size_t uplo_len);
}

TRAILERCERT_SDP_DETAIL_BEGIN

namespace {

int as_int(Eigen::Index v) {
  if (v > Eigen::Index{1} << 30) throw std::length_error("sdp: a block too large for the BLAS interface");
  return static_cast<int>(v);
}

// The lower triangle of the symmetric X with its diagonal halved: X = H + Hᵀ.
Eigen::MatrixXd lower_half(ConstMatRef x) {
  Eigen::MatrixXd h = x.triangularView<Eigen::Lower>();
  h.diagonal() *= 0.5;
  return h;
}

// The lower triangle of `out`, mirrored into its upper one.
void mirror_lower(MatRef out) { out.triangularView<Eigen::StrictlyUpper>() = out.transpose(); }

}  // namespace

void multiply(ConstMatRef a, bool transpose_a, ConstMatRef b, bool transpose_b, MatRef out) {
  const int m = as_int(transpose_a ? a.cols() : a.rows());
  const int k = as_int(transpose_a ? a.rows() : a.cols());
  const int n = as_int(transpose_b ? b.rows() : b.cols());
  if ((transpose_b ? b.cols() : b.rows()) != k || out.rows() != m || out.cols() != n)
    throw std::invalid_argument("sdp: multiply with mismatched sizes");
  const int lda = as_int(a.outerStride()), ldb = as_int(b.outerStride()), ldc = as_int(out.outerStride());
  const double one = 1.0, zero = 0.0;
  const char ta = transpose_a ? 'T' : 'N', tb = transpose_b ? 'T' : 'N';
  if (m == 0 || n == 0) return;
  if (k == 0) {
    out.setZero();
    return;
  }
  dgemm_(&ta, &tb, &m, &n, &k, &one, a.data(), &lda, b.data(), &ldb, &zero, out.data(), &ldc, 1, 1);
}

void gram(ConstMatRef a, bool transpose, MatRef out) {
  const int n = as_int(transpose ? a.cols() : a.rows());
  const int k = as_int(transpose ? a.rows() : a.cols());
  if (out.rows() != n || out.cols() != n) throw std::invalid_argument("sdp: gram with mismatched sizes");
  if (n == 0) return;
  if (k == 0) {
    out.setZero();
    return;
  }
  const int lda = as_int(a.outerStride()), ldc = as_int(out.outerStride());
  const double one = 1.0, zero = 0.0;
  const char uplo = 'L', trans = transpose ? 'T' : 'N';
  dsyrk_(&uplo, &trans, &n, &k, &one, a.data(), &lda, &zero, out.data(), &ldc, 1, 1);
  mirror_lower(out);
}

namespace {

// Rᵀ X R = Rᵀ H R + (Rᵀ H R)ᵀ with X = H + Hᵀ, H lower triangular: T = H R by dtrmm (half a
// product), then Rᵀ T + Tᵀ R by dsyr2k (one triangle of two products): 1.5 n³ multiply–adds
// instead of the 2 n³ of two dgemm, and the result exactly symmetric.  R X Rᵀ (r_on_the_left)
// likewise, with T = R H and T Rᵀ + R Tᵀ.
void symmetric_congruence(ConstMatRef r, ConstMatRef x, MatRef out, bool r_on_the_left) {
  const int n = as_int(x.rows()), k = as_int(r_on_the_left ? r.rows() : r.cols());
  if (x.cols() != n || (r_on_the_left ? r.cols() : r.rows()) != n || out.rows() != k || out.cols() != k)
    throw std::invalid_argument("sdp: congruence with mismatched sizes");
  if (k == 0) return;
  if (n == 0) {
    out.setZero();
    return;
  }
  const Eigen::MatrixXd h = lower_half(x);
  Eigen::MatrixXd t = r;  // contiguous: leading dimension t.rows()
  const double one = 1.0, zero = 0.0;
  const int ldr = as_int(r.outerStride()), ldt = as_int(t.rows()), ldo = as_int(out.outerStride());
  if (r_on_the_left) {
    dtrmm_("R", "L", "N", "N", &k, &n, &one, h.data(), &n, t.data(), &ldt, 1, 1, 1, 1);
    dsyr2k_("L", "N", &k, &n, &one, t.data(), &ldt, r.data(), &ldr, &zero, out.data(), &ldo, 1, 1);
  } else {
    dtrmm_("L", "L", "N", "N", &n, &k, &one, h.data(), &n, t.data(), &ldt, 1, 1, 1, 1);
    dsyr2k_("L", "T", &k, &n, &one, r.data(), &ldr, t.data(), &ldt, &zero, out.data(), &ldo, 1, 1);
  }
  mirror_lower(out);
}

}  // namespace

void congruence_transposed(ConstMatRef r, ConstMatRef x, MatRef out) { symmetric_congruence(r, x, out, false); }

void congruence(ConstMatRef r, ConstMatRef x, MatRef out) { symmetric_congruence(r, x, out, true); }

void lower_solve(ConstMatRef l, MatRef b) {
  const int m = as_int(b.rows()), n = as_int(b.cols());
  if (l.rows() != b.rows() || l.cols() != b.rows()) throw std::invalid_argument("sdp: lower_solve with mismatched sizes");
  if (m == 0 || n == 0) return;
  const int lda = as_int(l.outerStride()), ldb = as_int(b.outerStride());
  const double one = 1.0;
  dtrsm_("L", "L", "N", "N", &m, &n, &one, l.data(), &lda, b.data(), &ldb, 1, 1, 1, 1);
}

void times_lower(MatRef b, ConstMatRef l) {
  const int m = as_int(b.rows()), n = as_int(b.cols());
  if (l.rows() != b.cols() || l.cols() != b.cols()) throw std::invalid_argument("sdp: times_lower with mismatched sizes");
  if (m == 0 || n == 0) return;
  const int lda = as_int(l.outerStride()), ldb = as_int(b.outerStride());
  const double one = 1.0;
  dtrmm_("R", "L", "N", "N", &m, &n, &one, l.data(), &lda, b.data(), &ldb, 1, 1, 1, 1);
}

bool cholesky_inverse(ConstMatRef l, MatRef out) {
  const int n = as_int(l.rows());
  if (l.cols() != l.rows() || out.rows() != l.rows() || out.cols() != l.rows())
    throw std::invalid_argument("sdp: cholesky_inverse with mismatched sizes");
  if (n == 0) return true;
  out = l;
  const int lda = as_int(out.outerStride());
  int info = 0;
  dpotri_("L", &n, out.data(), &lda, &info, 1);
  if (info != 0) return false;
  mirror_lower(out);
  return true;
}

bool cholesky(MatRef a) {
  const int n = as_int(a.rows()), lda = as_int(a.outerStride());
  if (a.cols() != a.rows()) throw std::invalid_argument("sdp: cholesky of a non-square matrix");
  if (n == 0) return true;
  const char uplo = 'L';
  int info = 0;
  dpotrf_(&uplo, &n, a.data(), &lda, &info, 1);
  return info == 0;
}

void cholesky_solve(ConstMatRef factor, Eigen::Ref<Eigen::VectorXd> b) {
  const int n = as_int(factor.rows()), lda = as_int(factor.outerStride()), inc = 1;
  if (b.size() != factor.rows() || factor.cols() != factor.rows())
    throw std::invalid_argument("sdp: cholesky_solve with mismatched sizes");
  if (n == 0) return;
  // Two triangular solves (dtrsv) rather than dpotrs, which goes through the matrix kernel dtrsm
  // even for one right-hand side: 20 µs instead of 45 µs for m = 229, 77 µs instead of 194 µs
  // for m = 498 (OpenBLAS 0.3.21, one thread).
  const char lower = 'L', no = 'N', transposed = 'T';
  dtrsv_(&lower, &no, &no, &n, factor.data(), &lda, b.data(), &inc, 1, 1, 1);          // L y = b
  dtrsv_(&lower, &transposed, &no, &n, factor.data(), &lda, b.data(), &inc, 1, 1, 1);  // Lᵀ x = y
}

void symmetric_multiply_upper(ConstMatRef a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  const int n = as_int(a.rows()), lda = as_int(a.outerStride()), inc = 1;
  if (a.cols() != a.rows() || x.size() != a.rows()) throw std::invalid_argument("sdp: symmetric_multiply_upper with mismatched sizes");
  y.resize(n);
  if (n == 0) return;
  const char upper = 'U';
  const double one = 1.0, zero = 0.0;
  dsymv_(&upper, &n, &one, a.data(), &lda, x.data(), &inc, &zero, y.data(), &inc, 1);
}

namespace {

// dsyevd on the lower triangle of A: eigenvalues, and the eigenvectors into `matrix` (which starts
// as a copy of A) when JOBZ = 'V'; with 'N' the tridiagonal's eigenvalues only, a fraction of the
// cost.
bool syevd(char jobz, ConstMatRef a, Eigen::VectorXd& values, Eigen::MatrixXd& matrix) {
  const int n = as_int(a.rows());
  matrix = a;
  values.resize(n);
  if (n == 0) return true;
  const char uplo = 'L';
  int info = 0, lwork = -1, liwork = -1, iwork_size = 0;
  double work_size = 0;
  dsyevd_(&jobz, &uplo, &n, matrix.data(), &n, values.data(), &work_size, &lwork, &iwork_size, &liwork, &info, 1,
          1);
  if (info != 0 || !(work_size >= 1) || work_size > double(Eigen::Index{1} << 30)) return false;
  lwork = static_cast<int>(work_size) + 1;
  liwork = iwork_size;
  std::vector<double> work(static_cast<std::size_t>(lwork));
  std::vector<int> iwork(static_cast<std::size_t>(liwork));
  dsyevd_(&jobz, &uplo, &n, matrix.data(), &n, values.data(), work.data(), &lwork, iwork.data(), &liwork, &info,
          1, 1);
  return info == 0;
}

}  // namespace

bool symmetric_eigen(ConstMatRef a, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
  return syevd('V', a, values, vectors);
}

bool symmetric_eigenvalues(ConstMatRef a, Eigen::VectorXd& values) {
  Eigen::MatrixXd scratch;
  return syevd('N', a, values, scratch);
}

TRAILERCERT_SDP_DETAIL_END
