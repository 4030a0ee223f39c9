// The task-file format of docs/tasks.md, read field by field with json_fields.
#include "task_file.hpp"

#include <cmath>
#include <cstdlib>

#include "json_fields.hpp"
#include "task_fields.hpp"

extern "C" {
#include "ks_link.h"
}

#ifndef KS_TASK_DIR
#define KS_TASK_DIR "host/tasks"
#endif

namespace ks {

namespace {

using jsonf::Field;
using jsonf::Object;

constexpr double kUnitTol = 1e-6;  // |norm - 1| allowed for unit axes and quaternions

std::string num(double x)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
}

FrameMotion read_frame(const Field &f)
{
    Object o = f.object("an object frame {start, motion}", {"start", "motion"});
    FrameMotion fm;
    fm.start = read_task_pose(o.req("start"));
    auto mf = o.opt("motion");
    if (!mf) return fm;  // a fixed frame
    Object m = mf->object("a motion {axis, rot_rate, lin_vel, period, profile}",
                          {"axis", "rot_rate", "lin_vel", "period", "profile"});
    Field af = m.req("axis");
    fm.axis = af.vec3("a unit axis [x, y, z]");
    if (std::fabs(fm.axis.norm() - 1.0) > kUnitTol) af.fail("a unit axis [x, y, z] (norm 1 within 1e-6)", "norm " + num(fm.axis.norm()));
    fm.rot_rate = m.req("rot_rate").number("a rotation rate (rad/s)");
    fm.lin_vel = m.req("lin_vel").vec3("a linear velocity [vx, vy, vz] (m/s)");
    fm.period = m.req("period").number("a period > 0 (s; leave out motion for a fixed frame)", [](double x) { return x > 0; });
    if (auto pf = m.opt("profile")) {
        const char *what = "a motion profile \"triangle\", \"minjerk\" or \"cosine\"";
        if (!parse_motion_profile(pf->string(what), fm.profile)) pf->fail(what);
    }
    return fm;
}

bool positive(double x) { return x > 0; }

float read_mu(const Field &f) { return float(f.number("a gain mu in (0, 1)", [](double x) { return x > 0 && x < 1; })); }
float read_lambda(const Field &f) { return float(f.number("a damping lambda > 0", positive)); }
float read_subbase_gain(const Field &f) { return float(f.number("a sub-base gain >= 0", [](double x) { return x >= 0; })); }
float read_eta(const Field &f) { return float(f.number("a network rate eta in [0, 1)", [](double x) { return x >= 0 && x < 1; })); }

ks_params read_sim(const Field &f)
{
    Object o = f.object("simulator parameters {mu, lambda, dt, char_length, subbase_gain, network}",
                        {"mu", "lambda", "dt", "char_length", "subbase_gain", "network"});
    ks_params p;
    ks_params_default(&p);
    p.mu = read_mu(o.req("mu"));
    p.lambda = read_lambda(o.req("lambda"));
    p.dt = float(o.req("dt").number("a period dt > 0 (s)", positive));
    p.char_length = float(o.req("char_length").number("a characteristic length > 0 (m)", positive));
    float g = read_subbase_gain(o.req("subbase_gain"));
    for (float &s : p.subbase_gain) s = g;
    Object n = o.req("network").object("network parameters {eta, c, sigma, delta}", {"eta", "c", "sigma", "delta"});
    p.net.eta = read_eta(n.req("eta"));
    p.net.c = float(n.req("c").number("a tanh slope c > 0", positive));
    p.net.sigma = float(n.req("sigma").number("a sigma > 0", positive));
    p.net.delta = float(n.req("delta").number("a delta > 0", positive));
    return p;
}

FirmwareGains read_firmware(const Field &f)
{
    Object o = f.object("firmware gains {method, network, mu, lambda, subbase_gain, network_eta}",
                        {"method", "network", "mu", "lambda", "subbase_gain", "network_eta"});
    FirmwareGains g;
    Field mf = o.req("method");
    std::string m = mf.string("a method \"traditional\" or \"subbase\"");
    if (m != "traditional" && m != "subbase") mf.fail("a method \"traditional\" or \"subbase\"");
    g.method = m == "subbase" ? KS_METHOD_SUBBASE : KS_METHOD_TRADITIONAL;
    g.network = o.req("network").boolean("true or false (the competitive network on or off)");
    g.mu = read_mu(o.req("mu"));
    g.lambda = read_lambda(o.req("lambda"));
    g.subbase_gain = read_subbase_gain(o.req("subbase_gain"));
    g.network_eta = read_eta(o.req("network_eta"));
    return g;
}

std::string count_of(int n, const char *what) { return std::to_string(n) + " " + what; }

void read_ees(const Field &f, int robot_ees, TaskMotion &task)
{
    std::string what = robot_ees > 0 ? "an array of " + count_of(robot_ees, "EEs (the robot's EE count)")
                                     : "an array of 1.." + count_of(KS_MAX_EES, "EEs");
    long nf = static_cast<long>(task.frames.size());
    for (const Field &e : f.array(robot_ees > 0 ? robot_ees : 1, robot_ees > 0 ? robot_ees : KS_MAX_EES, what)) {
        Object o = e.object("an EE {frame, grasp}", {"frame", "grasp"});
        int frame = int(o.req("frame").integer(0, nf - 1, "an object frame id 0.." + std::to_string(nf - 1)));
        task.grasps.push_back(grasp_at(task, frame, read_task_pose(o.req("grasp"))));
    }
}

// couplings: frames that are parts of one object (the pliers' two handles), each frame in one at most
std::vector<std::vector<int>> read_couplings(const Field &f, long nf)
{
    const std::string frame_id = "an object frame id 0.." + std::to_string(nf - 1);
    std::vector<std::vector<int>> all;
    std::vector<bool> used(static_cast<size_t>(nf), false);
    for (const Field &c : f.array(1, nf, "an array of couplings, each an array of 2.." + std::to_string(nf) + " frame ids")) {
        std::vector<int> frames;
        for (const Field &v : c.array(2, nf, "a coupling: an array of 2.." + std::to_string(nf) + " frame ids")) {
            const int id = int(v.integer(0, nf - 1, frame_id));
            if (used[static_cast<size_t>(id)]) v.fail(frame_id + " that no other coupling names (each frame is in one object)");
            used[static_cast<size_t>(id)] = true;
            frames.push_back(id);
        }
        all.push_back(frames);
    }
    return all;
}

std::vector<float> read_start(const Field &f, int robot_joints)
{
    std::string what = robot_joints > 0 ? "an array of " + count_of(robot_joints, "joint positions (the robot's joints, rad)")
                                        : "an array of 1.." + count_of(KS_MAX_JOINTS, "joint positions (rad)");
    std::vector<float> q;
    for (const Field &v : f.array(robot_joints > 0 ? robot_joints : 1, robot_joints > 0 ? robot_joints : KS_MAX_JOINTS, what))
        q.push_back(float(v.number("a joint position (rad)")));
    return q;
}

std::string read_name(const Field &f)
{
    const char *what = "a name of lower-case letters, digits and _";
    std::string s = f.string(what);
    if (s.empty()) f.fail(what);
    for (char c : s)
        if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) f.fail(what);
    return s;
}

TaskFile read_task(const std::string &path, int robot_joints, int robot_ees)
{
    nlohmann::json root = jsonf::parse_file(path);
    Object o = Field(&root, "", path).object("a task object (docs/tasks.md)",
                                             {"name", "description", "robot", "frames", "ees", "start", "duration",
                                              "pose_rate", "reach", "sim", "firmware", "vision", "couplings"});
    TaskFile t;
    t.path = path;
    t.name = read_name(o.req("name"));
    if (auto d = o.opt("description")) t.description = d->string("a string");
    t.robot = o.req("robot").string("a robot name (firmware/robots/<name>.urdf)");
    for (const Field &f : o.req("frames").array(1, KS_LINK_MAX_FRAMES, "an array of 1.." + count_of(KS_LINK_MAX_FRAMES, "object frames")))
        t.task.frames.push_back(read_frame(f));
    read_ees(o.req("ees"), robot_ees, t.task);
    if (auto c = o.opt("couplings")) t.task.couplings = read_couplings(*c, static_cast<long>(t.task.frames.size()));
    t.start = read_start(o.req("start"), robot_joints);
    t.task.duration = o.req("duration").number("a task duration in (0, 1e7] (s)", [](double x) { return x > 0 && x <= 1e7; });
    t.rate_hz = o.req("pose_rate").number("a pose rate in [0.1, 1000] (Hz)", [](double x) { return x >= kPoseRateMinHz && x <= kPoseRateMaxHz; });
    Object r = o.req("reach").object("reach-phase settings {tol, periods_max}", {"tol", "periods_max"});
    t.reach_tol = float(r.req("tol").number("a weighted error norm > 0", positive));
    t.reach_periods_max = int(r.req("periods_max").integer(1, 10000000, "a period count 1..10000000"));
    t.sim_params = read_sim(o.req("sim"));
    t.firmware = read_firmware(o.req("firmware"));
    if (auto v = o.opt("vision")) t.vision = read_task_vision(*v, t.task.frames);
    return t;
}

}  // namespace

Eigen::Isometry3d read_task_pose(const jsonf::Field &f)
{
    const std::string what = "a pose {position, rotvec or quaternion}";
    jsonf::Object o = f.object(what, {"position", "rotvec", "quaternion"});
    Eigen::Vector3d p = o.req("position").vec3("a position [x, y, z] (m)");
    auto rv = o.opt("rotvec");
    auto q = o.opt("quaternion");
    if (rv.has_value() == q.has_value())
        f.fail("exactly one of rotvec [rx, ry, rz] (rad) or quaternion [w, x, y, z]", rv ? "both" : "neither");
    if (rv) {
        Eigen::Vector3d r = rv->vec3("a rotation vector [rx, ry, rz] (rad)");
        if (r.norm() > M_PI + kUnitTol) rv->fail("a rotation vector of angle <= pi (rad, not degrees)", "angle " + num(r.norm()));
        return pose_from_rotvec(p, r);
    }
    std::vector<Field> c = q->array(4, 4, "a unit quaternion [w, x, y, z]");
    double w[4];
    for (int k = 0; k < 4; k++) w[k] = c[static_cast<size_t>(k)].number("a finite number");
    Eigen::Quaterniond qq(w[0], w[1], w[2], w[3]);
    if (std::fabs(qq.norm() - 1.0) > kUnitTol) q->fail("a unit quaternion [w, x, y, z] (norm 1 within 1e-6)", "norm " + num(qq.norm()));
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = qq.normalized().toRotationMatrix();
    t.translation() = p;
    return t;
}

TaskFile load_task_file(const std::string &path, int robot_joints, int robot_ees)
{
    try {
        return read_task(path, robot_joints, robot_ees);
    } catch (const jsonf::Error &e) {
        throw TaskFileError(e.what());
    }
}

std::string task_path(const std::string &name)
{
    const char *dir = std::getenv("KINSYNC_TASKS");
    return std::string(dir && *dir ? dir : KS_TASK_DIR) + "/" + name + ".json";
}

}  // namespace ks
