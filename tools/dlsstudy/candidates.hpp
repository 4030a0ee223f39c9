// The float DLS solvers kinsync-dls-study compares with ks_dls_solve (Householder QR of [J; sqrt(lambda) I]):
// x = J^T (J J^T + lambda I)^-1 v for a float J, by a Cholesky factor of a Gram matrix.
#pragma once

#include <Eigen/Dense>

namespace ks {

using MatF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecF = Eigen::VectorXf;

// Cholesky of J J^T + lambda I (m x m), x = J^T y; `refine` steps of refinement on the residual from J
VecF dls_cholesky_rows(const MatF &j, const VecF &v, float lambda, int refine);
// Cholesky of J^T J + lambda I (n x n); same refinement
VecF dls_cholesky_cols(const MatF &j, const VecF &v, float lambda, int refine);
// the smaller of the two, its refinement residuals summed compensated (about twice float precision)
VecF dls_cholesky_exact_residual(const MatF &j, const VecF &v, float lambda, int refine);
// the smaller of the two
VecF dls_cholesky_smaller(const MatF &j, const VecF &v, float lambda, int refine);

}  // namespace ks
