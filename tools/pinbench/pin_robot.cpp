#include "pin_robot.hpp"

#include <exception>

#include <pinocchio/parsers/urdf.hpp>

extern "C" {
#include "ks_robots.h"
}

namespace ks_pin {

namespace {

bool fail(std::string &why, const std::string &msg)
{
    why = msg;
    return false;
}

// ks joint type of a one-dof Pinocchio joint (RX/RY/RZ/revolute unaligned; PX/PY/PZ/prismatic unaligned), -1 if neither.
int ks_type_of(const pinocchio::JointModel &j)
{
    const std::string sn = j.shortname();
    if (sn.rfind("JointModelR", 0) == 0) return KS_JOINT_REVOLUTE;
    if (sn.rfind("JointModelP", 0) == 0) return KS_JOINT_PRISMATIC;
    return -1;
}

}  // namespace

bool load_pin_robot(const char *name, PinRobot &r, std::string &why)
{
    r.m = ks_robot_find(name);
    if (!r.m) return fail(why, std::string("robot ") + name + " not in the registry");
    const std::string path = std::string("firmware/robots/") + name + ".urdf";
    try {
        pinocchio::urdf::buildModel(path, r.model);
    } catch (const std::exception &e) {
        return fail(why, "Pinocchio cannot load " + path + " (run from the repository root): " + e.what());
    }
    const int n = r.m->n_joints;
    if (r.model.nq != n || r.model.nv != n)
        return fail(why, std::string(name) + ": Pinocchio has nq " + std::to_string(r.model.nq) + ", nv " +
                             std::to_string(r.model.nv) + ", the model " + std::to_string(n) + " joints");
    r.q_idx.assign(n, 0);
    for (int j = 0; j < n; j++) {
        const char *jn = r.m->joint_names[j];
        if (!r.model.existJointName(jn))
            return fail(why, std::string(name) + ": model joint " + jn + " not in Pinocchio's model");
        const pinocchio::JointModel &pj = r.model.joints[r.model.getJointId(jn)];
        if (pj.nq() != 1 || pj.nv() != 1 || ks_type_of(pj) != r.m->joints[j].type)
            return fail(why, std::string(name) + ": joint " + jn + " is " + pj.shortname() + " in Pinocchio's model");
        // nq == nv == 1 for every joint, so a joint's q index is its v index too
        r.q_idx[j] = pj.idx_q();
    }
    r.ee_frame.clear();
    for (int i = 0; i < r.m->n_ees; i++) {
        const char *en = r.m->ee_names[i];
        if (!r.model.existFrame(en))
            return fail(why, std::string(name) + ": EE " + en + " is no frame of Pinocchio's model");
        r.ee_frame.push_back(r.model.getFrameId(en));
    }
    return true;
}

}  // namespace ks_pin
