// The float DLS solvers kinsync-dls-study compares with ks_dls_solve: x = J^T (J J^T + lambda I)^-1 v for a
// float J, all in float (ks_dls_solve's refinement residual is the only sum carried in twice float precision).
#pragma once

#include <Eigen/Dense>

namespace ks {

using MatF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using VecF = Eigen::VectorXf;

// Householder QR of [J; sqrt(lambda) I] with rows sorted by decreasing norm and columns pivoted (the
// unpivoted QR is ks_dls_solve's factor; its numbers alone are in docs/planner.md, measured before the switch)
VecF dls_qr_pivoted(const MatF &j, const VecF &v, float lambda);
// Cholesky of J J^T + lambda I (m x m), x = J^T y; `refine` steps of refinement on the residual from J
VecF dls_cholesky_rows(const MatF &j, const VecF &v, float lambda, int refine);
// Cholesky of J^T J + lambda I (n x n); same refinement
VecF dls_cholesky_cols(const MatF &j, const VecF &v, float lambda, int refine);
// the smaller of the two
VecF dls_cholesky_smaller(const MatF &j, const VecF &v, float lambda, int refine);

}  // namespace ks
