#include "task_motion.hpp"

#include <cmath>

namespace ks {

// Distance travelled along the out-and-back path, in seconds of outward motion.
static double triangle(double tau, double period)
{
    if (tau <= 0.0 || period <= 0.0) return 0.0;
    double ph = std::fmod(tau, period);
    return ph <= 0.5 * period ? ph : period - ph;
}

bool parse_motion_profile(const std::string &name, MotionProfile &p)
{
    for (MotionProfile q : {MotionProfile::Triangle, MotionProfile::MinJerk, MotionProfile::Cosine})
        if (name == motion_profile_name(q)) {
            p = q;
            return true;
        }
    return false;
}

const char *motion_profile_name(MotionProfile p)
{
    return p == MotionProfile::MinJerk ? "minjerk" : p == MotionProfile::Cosine ? "cosine" : "triangle";
}

// The triangle's distance u in [0, half] retimed by the profile: the same ends, at rest at both.
static double retime(MotionProfile p, double u, double half)
{
    if (p == MotionProfile::Triangle || half <= 0.0) return u;
    const double w = u / half;
    const double s = p == MotionProfile::MinJerk ? w * w * w * (10.0 + w * (-15.0 + 6.0 * w)) : 0.5 - 0.5 * std::cos(M_PI * w);
    return half * s;
}

Eigen::Isometry3d FrameMotion::at(double tau) const
{
    double u = retime(profile, triangle(tau, period), 0.5 * period);
    Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
    f.linear() = Eigen::AngleAxisd(rot_rate * u, axis.normalized()).toRotationMatrix() * start.linear();
    f.translation() = start.translation() + lin_vel * u;
    return f;
}

Eigen::Isometry3d TaskMotion::target(int ee, double tau) const
{
    const Grasp &g = grasps.at(static_cast<size_t>(ee));
    return frames.at(static_cast<size_t>(g.frame)).at(tau) * g.offset;
}

std::vector<int> TaskMotion::ee_groups() const
{
    // object of each frame: the first frame of its coupling, else itself
    std::vector<int> object(frames.size());
    for (size_t f = 0; f < frames.size(); f++) object[f] = static_cast<int>(f);
    for (const auto &c : couplings)
        for (int f : c) object.at(static_cast<size_t>(f)) = object.at(static_cast<size_t>(c.front()));
    std::vector<int> group(grasps.size(), 0);
    if (!holds) return group;
    int next = 1;
    std::vector<int> number(frames.size(), 0);  // group number of each object, 0 until it has one
    for (size_t i = 0; i < grasps.size(); i++) {
        const int obj = object.at(static_cast<size_t>(grasps[i].frame));
        int members = 0;
        for (const auto &g : grasps) members += object.at(static_cast<size_t>(g.frame)) == obj;
        if (members < 2) continue;
        if (!number[static_cast<size_t>(obj)]) number[static_cast<size_t>(obj)] = next++;
        group[i] = number[static_cast<size_t>(obj)];
    }
    return group;
}

Grasp grasp_at(const TaskMotion &task, int frame, const Eigen::Isometry3d &init)
{
    Grasp g;
    g.frame = frame;
    g.offset = task.frames.at(static_cast<size_t>(frame)).start.inverse() * init;
    return g;
}

Eigen::Isometry3d pose_from_rotvec(const Eigen::Vector3d &p, const Eigen::Vector3d &rv)
{
    Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
    double th = rv.norm();
    if (th > 0.0) f.linear() = Eigen::AngleAxisd(th, rv / th).toRotationMatrix();
    f.translation() = p;
    return f;
}

Eigen::Vector3d rotvec_of(const Eigen::Matrix3d &r)
{
    Eigen::AngleAxisd aa(r);
    return aa.axis() * aa.angle();
}

}  // namespace ks
