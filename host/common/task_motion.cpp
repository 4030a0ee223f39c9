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

Eigen::Isometry3d FrameMotion::at(double tau) const
{
    double u = triangle(tau, period);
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
