#include "poses.hpp"

#include <algorithm>

namespace ks {

kinsync::ks_object_poses_t object_poses(const TaskMotion &task, double tau, int64_t stamp_us, int32_t seq)
{
    kinsync::ks_object_poses_t m;
    m.utime = stamp_us;
    m.seq = seq;
    m.source = "taskgen";
    for (size_t k = 0; k < task.frames.size(); k++) {
        Eigen::Isometry3d x = task.frames[k].at(tau);
        Eigen::Quaterniond q(x.linear());
        if (q.w() < 0) q.coeffs() = -q.coeffs();
        kinsync::ks_object_frame_t f;
        f.id = static_cast<int32_t>(k);
        f.stamp_us = stamp_us;
        for (int c = 0; c < 3; c++) f.position[c] = x.translation()[c];
        f.orientation[0] = q.w();
        f.orientation[1] = q.x();
        f.orientation[2] = q.y();
        f.orientation[3] = q.z();
        f.quality = 1.0f;
        m.frames.push_back(f);
    }
    m.n_frames = static_cast<int16_t>(m.frames.size());
    return m;
}

double task_time(double t_run, double hold) { return std::max(0.0, t_run - hold); }

}  // namespace ks
