// The traditional DLS step written on Pinocchio, make bench's second anchor, in Scalar = double or float:
// computeJointJacobians (which does the forward kinematics too), the EE frames' placements only, their
// Jacobians in LOCAL_WORLD_ALIGNED (our convention: the EE origin's linear velocity and the angular
// velocity, base axes), errors as twists, weighted rows stacked like KdlPlanner (tools/bench/bench.cpp),
// dtheta = J^T (J J^T + lambda I)^-1 vbar by Eigen's LDLT, pinocchio::integrate. No limits, no network.
// Every matrix is kept between periods, so a step allocates nothing.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/spatial/explog.hpp>

#include "pin_robot.hpp"

extern "C" {
#include "ks_kin.h"
#include "ks_planner.h"
}

namespace ks_pin {

template <typename S>
class PinPlanner {
public:
    using Model = pinocchio::ModelTpl<S>;
    using Data = pinocchio::DataTpl<S>;
    using SE3 = pinocchio::SE3Tpl<S>;
    using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
    using Mat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
    using Vec6 = Eigen::Matrix<S, 6, 1>;

    PinPlanner(const Model &model, const PinRobot &r, const ks_params &p)
        : model_(model), data_(model), r_(r), p_(p),
          rows_(r.m->task_dim == 3 ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5}),
          // getFrameJacobian writes only the columns of the EE's supporting joints: zero the rest once
          jf_(r.m->n_ees, Data::Matrix6x::Zero(6, model.nv)),
          J_(static_cast<int>(rows_.size()) * r.m->n_ees, model.nv), v_(J_.rows()), A_(J_.rows(), J_.rows()),
          y_(J_.rows()), dq_(model.nv), qn_(model.nq), ldlt_(J_.rows())
    {
    }

    // q in Pinocchio's order from joint positions in the ks_model's order.
    Vec config(const std::vector<float> &theta) const
    {
        Vec q(model_.nq);
        for (size_t j = 0; j < theta.size(); j++) q(r_.q_idx[j]) = static_cast<S>(theta[j]);
        return q;
    }

    void step(Vec &q, const std::vector<ks_target> &tg)
    {
        const int b = static_cast<int>(rows_.size());
        kinematics(q);
        for (int i = 0; i < r_.m->n_ees; i++) {
            const SE3 t = se3(tg[i].now), tn = se3(tg[i].next);
            const Vec6 e = twist(data_.oMf[r_.ee_frame[i]], t), dt = twist(t, tn);
            for (int k = 0; k < b; k++) {
                const int row = rows_[k];
                const S w = row < 3 ? S(1) / static_cast<S>(p_.char_length) : S(1);
                v_(i * b + k) = w * (static_cast<S>(p_.mu) * e(row) + dt(row));
                J_.row(i * b + k) = w * jf_[i].row(row);
            }
        }
        A_.noalias() = J_ * J_.transpose();
        A_.diagonal().array() += static_cast<S>(p_.lambda);
        ldlt_.compute(A_);
        y_ = ldlt_.solve(v_);
        dq_.noalias() = J_.transpose() * y_;
        pinocchio::integrate(model_, q, dq_, qn_);
        q.swap(qn_);
    }

    // Largest |difference| between this step's EE poses and Jacobians at theta and ours (ks_fk,
    // ks_jacobian): rotation and Jacobian entries, positions in m.
    double max_diff_from_ours(const std::vector<float> &theta)
    {
        const ks_model *m = r_.m;
        ks_kin k;
        ks_fk(m, theta.data(), &k);
        kinematics(config(theta));
        double d = 0;
        for (int i = 0; i < m->n_ees; i++) {
            float jac[6][KS_MAX_JOINTS];
            ks_jacobian(m, &k, i, jac);
            const SE3 &x = data_.oMf[r_.ee_frame[i]];
            for (int a = 0; a < 3; a++) {
                d = std::max(d, std::fabs(double(x.translation()(a)) - k.ee[i].p[a]));
                for (int c = 0; c < 3; c++) d = std::max(d, std::fabs(double(x.rotation()(a, c)) - k.ee[i].r[3 * a + c]));
            }
            for (int row = 0; row < 6; row++)
                for (int j = 0; j < m->n_joints; j++)
                    d = std::max(d, std::fabs(double(jf_[i](row, r_.q_idx[j])) - jac[row][j]));
        }
        return d;
    }

private:
    // Joint frames and Jacobians, then the EE frames' placements and Jacobians (into jf_).
    void kinematics(const Vec &q)
    {
        pinocchio::computeJointJacobians(model_, data_, q);
        for (int i = 0; i < r_.m->n_ees; i++) {
            pinocchio::updateFramePlacement(model_, data_, r_.ee_frame[i]);
            pinocchio::getFrameJacobian(model_, data_, r_.ee_frame[i], pinocchio::LOCAL_WORLD_ALIGNED, jf_[i]);
        }
    }

    static SE3 se3(const ks_pose &x)
    {
        const Eigen::Matrix<S, 3, 1> rv(x.rv[0], x.rv[1], x.rv[2]), p(x.p[0], x.p[1], x.p[2]);
        return SE3(pinocchio::exp3(rv), p);
    }

    // The twist from a to b like KDL::diff: b's position minus a's, and the rotation vector of
    // R_b R_a^T, both on base axes.
    static Vec6 twist(const SE3 &a, const SE3 &b)
    {
        Vec6 t;
        t.template head<3>() = b.translation() - a.translation();
        t.template tail<3>() = pinocchio::log3(Eigen::Matrix<S, 3, 3>(b.rotation() * a.rotation().transpose()));
        return t;
    }

    const Model &model_;
    Data data_;
    const PinRobot &r_;
    const ks_params &p_;
    std::vector<int> rows_;
    std::vector<typename Data::Matrix6x> jf_;
    Mat J_;
    Vec v_;
    Mat A_;
    Vec y_, dq_, qn_;
    Eigen::LDLT<Mat> ldlt_;
};

}  // namespace ks_pin
