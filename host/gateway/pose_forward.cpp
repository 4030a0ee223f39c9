#include "pose_forward.hpp"

#include <cmath>
#include <cstdio>

#include "kinsync/ks_object_poses_t.hpp"
#include "lcm_msg.hpp"

namespace ks::gw {

namespace {

constexpr size_t kMaxSources = 8;

std::string frame_text(int32_t id, const char *what)
{
    char b[160];
    std::snprintf(b, sizeof b, "OBJECT_POSES frame %d: %s", static_cast<int>(id), what);
    return b;
}

bool all_finite(const kinsync::ks_object_frame_t &f)
{
    for (double v : f.position)
        if (!std::isfinite(v)) return false;
    for (double v : f.orientation)
        if (!std::isfinite(v)) return false;
    return std::isfinite(f.quality);
}

// The first thing wrong with frame f at host time now, as a reject; Reject::N when it is valid.
Reject check_frame(const kinsync::ks_object_frame_t &f, int n_frames, const PoseLimits &lim, int64_t now,
                   std::string &why)
{
    char b[120];
    if (f.id < 0 || f.id >= n_frames) {
        std::snprintf(b, sizeof b, "id not an object frame of the task (0..%d)", n_frames - 1);
        why = b;
        return Reject::LcmFrameId;
    }
    if (!all_finite(f)) {
        why = "NaN or infinite position, orientation or quality";
        return Reject::LcmNotFinite;
    }
    const double qn = std::sqrt(f.orientation[0] * f.orientation[0] + f.orientation[1] * f.orientation[1] +
                                f.orientation[2] * f.orientation[2] + f.orientation[3] * f.orientation[3]);
    if (!(std::fabs(qn - 1.0) <= lim.quat_tol)) {
        std::snprintf(b, sizeof b, "orientation |q| = %.6g, not a unit quaternion (tolerance %g)", qn, lim.quat_tol);
        why = b;
        return Reject::LcmQuaternion;
    }
    if (!(f.quality >= 0.0f && f.quality <= 1.0f)) {
        std::snprintf(b, sizeof b, "quality %g outside 0..1", static_cast<double>(f.quality));
        why = b;
        return Reject::LcmQuality;
    }
    if (f.stamp_us > now + lim.future_us) {
        std::snprintf(b, sizeof b, "stamp %.1f ms in the future", static_cast<double>(f.stamp_us - now) / 1e3);
        why = b;
        return Reject::LcmStamp;
    }
    if (f.stamp_us < now - lim.max_age_us) {
        std::snprintf(b, sizeof b, "stamp %.1f ms old (limit %.0f ms)", (static_cast<double>(now) - static_cast<double>(f.stamp_us)) / 1e3,
                      static_cast<double>(lim.max_age_us) / 1e3);
        why = b;
        return Reject::LcmStamp;
    }
    return Reject::N;
}

}  // namespace

Eigen::Vector3d quat_to_rotvec(const Eigen::Quaterniond &q)
{
    // q and -q are the same rotation: take w >= 0 so that the angle 2 atan2(|v|, w) is at most pi.
    const double s = q.w() < 0.0 ? -1.0 : 1.0;
    const Eigen::Vector3d v = s * q.vec();
    const double n = v.norm();
    if (n < 1e-12) return 2.0 * v / (s * q.w());  // small angle: 2 atan(n / w) / n -> 2 / w
    return (2.0 * std::atan2(n, s * q.w()) / n) * v;
}

PoseForwarder::PoseForwarder(int n_frames, PoseLimits limits)
    : n_frames_(n_frames), limits_(limits), tracks_(static_cast<size_t>(n_frames)),
      link_seq_(static_cast<size_t>(n_frames), 0)
{
}

void PoseForwarder::count_seq(const std::string &source, int32_t seq, PoseBatch &b)
{
    for (auto &s : sources_) {
        if (s.source != source) continue;
        const int64_t gap = static_cast<int64_t>(seq) - s.seq - 1;
        if (gap > 0) b.seq_gaps += gap;  // a seq at or below the last one: the publisher restarted
        s.seq = seq;
        return;
    }
    if (sources_.size() >= kMaxSources) sources_.erase(sources_.begin());
    sources_.push_back({source, seq});
}

PoseBatch PoseForwarder::on_message(const void *data, int len, int64_t now, const ClockMap &clock, bool explain_decode)
{
    PoseBatch b;
    kinsync::ks_object_poses_t m{};
    std::string why;
    if (!lcm_decode(data, len, m, explain_decode ? &why : nullptr)) {
        char t[400] = "";
        if (explain_decode)
            std::snprintf(t, sizeof t, "OBJECT_POSES: %d bytes do not decode as ks_object_poses_t: %s", len, why.c_str());
        b.rejects.emplace_back(Reject::LcmDecode, t);
        return b;
    }
    b.decoded = true;
    count_seq(m.source, m.seq, b);
    if (m.n_frames > KS_LINK_MAX_FRAMES) {
        b.rejects.emplace_back(Reject::LcmFrames, "OBJECT_POSES: " + std::to_string(m.n_frames) + " frames, at most " +
                                                      std::to_string(KS_LINK_MAX_FRAMES));
        return b;
    }
    for (size_t i = 0; i < m.frames.size(); i++)
        for (size_t k = 0; k < i; k++)
            if (m.frames[i].id == m.frames[k].id) {
                b.rejects.emplace_back(Reject::LcmFrames, frame_text(m.frames[i].id, "given twice in one message"));
                return b;
            }
    for (const auto &f : m.frames) {
        std::string why;
        Reject r = check_frame(f, n_frames_, limits_, now, why);
        FrameTrack *tr = r == Reject::N ? &tracks_[static_cast<size_t>(f.id)] : nullptr;
        if (tr && tr->n > 0 && f.stamp_us <= tr->newest.stamp_us) {
            r = Reject::LcmStamp;
            why = "stamp not newer than the frame's previous pose";
        }
        if (r != Reject::N) {
            b.rejects.emplace_back(r, frame_text(f.id, why.c_str()));
            continue;
        }
        if (f.quality == 0.0f) {
            b.unusable++;
            continue;
        }
        const Eigen::Quaterniond q = Eigen::Quaterniond(f.orientation[0], f.orientation[1], f.orientation[2],
                                                        f.orientation[3]).normalized();
        StampedPose sp;
        sp.stamp_us = f.stamp_us;
        sp.pose.linear() = q.toRotationMatrix();
        sp.pose.translation() = Eigen::Vector3d(f.position[0], f.position[1], f.position[2]);
        ks_link_pose lp{};
        lp.frame_id = static_cast<uint8_t>(f.id);
        const Eigen::Vector3d rv = quat_to_rotvec(q);
        for (int c = 0; c < 3; c++) {
            lp.p[c] = static_cast<float>(f.position[c]);
            lp.rv[c] = static_cast<float>(rv[c]);
        }
        lp.quality = static_cast<uint8_t>(std::lround(static_cast<double>(f.quality) * 255.0));
        ks_can_frame probe[4];
        if (ks_link_enc_pose(probe, &lp) != 0) {
            b.rejects.emplace_back(Reject::LcmRange, frame_text(f.id, "position outside what the host link carries (+-2147 m)"));
            continue;
        }
        tr->before = tr->newest;
        tr->newest = sp;
        tr->n = tr->n < 2 ? tr->n + 1 : 2;
        if (!clock.valid()) {
            b.no_clock++;
            continue;
        }
        lp.stamp_us = clock.to_fw(f.stamp_us);
        lp.seq = link_seq_[static_cast<size_t>(f.id)]++;
        b.poses.push_back(lp);
    }
    return b;
}

}  // namespace ks::gw
