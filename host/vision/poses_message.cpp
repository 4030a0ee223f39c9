#include "poses_message.hpp"

namespace ks::vision {

kinsync::ks_object_poses_t poses_message(const std::vector<Detection> &dets, int64_t capture_us, int32_t seq, int64_t now_us)
{
    kinsync::ks_object_poses_t m;
    m.utime = now_us;
    m.seq = seq;
    m.source = "vision";
    for (const Detection &d : dets) {
        kinsync::ks_object_frame_t f;
        f.id = d.frame;
        f.stamp_us = capture_us;
        const Eigen::Vector3d p = d.pose.translation();
        Eigen::Quaterniond q(d.pose.linear());
        if (q.w() < 0) q.coeffs() = -q.coeffs();
        q.normalize();
        for (int i = 0; i < 3; i++) f.position[i] = p[i];
        f.orientation[0] = q.w();
        f.orientation[1] = q.x();
        f.orientation[2] = q.y();
        f.orientation[3] = q.z();
        f.quality = d.quality;
        m.frames.push_back(f);
    }
    m.n_frames = int16_t(m.frames.size());
    return m;
}

}  // namespace ks::vision
