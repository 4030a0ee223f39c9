// The float DLS solvers kinsync-dls-study compares with ks_dls_solve: x = J^T (J J^T + lambda I)^-1 v for a
// float J, all in float (ks_dls_solve's refinement residual is the only sum carried in twice float precision).
#pragma once

#include <Eigen/Dense>

namespace ks {

using MatF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecF = Eigen::VectorXf;

// Householder QR of [J; sqrt(lambda) I] (pivot: rows sorted by decreasing norm, columns pivoted), then
// `refine` steps of the corrected semi-normal equations; no pivot, no refinement: the solver before issue 12
VecF dls_qr(const MatF &j, const VecF &v, float lambda, bool pivot, int refine);
// Cholesky of J J^T + lambda I (m x m), x = J^T y; `refine` steps of refinement on the residual from J
VecF dls_cholesky_rows(const MatF &j, const VecF &v, float lambda, int refine);
// Cholesky of J^T J + lambda I (n x n); same refinement
VecF dls_cholesky_cols(const MatF &j, const VecF &v, float lambda, int refine);
// the smaller of the two
VecF dls_cholesky_smaller(const MatF &j, const VecF &v, float lambda, int refine);

}  // namespace ks
