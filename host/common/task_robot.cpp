// load_task_for_robot: a task file checked against the generated robot it names.
#include <cstdio>

#include "json_fields.hpp"
#include "task_file.hpp"

extern "C" {
#include "ks_robots.h"
}

namespace ks {

TaskFile load_task_for_robot(const std::string &path)
{
    // the robot first, so that sizes are checked against it while the file is read
    const ks_model *m = nullptr;
    try {
        nlohmann::json root = jsonf::parse_file(path);
        auto r = root.is_object() ? root.find("robot") : root.end();
        if (root.is_object() && r != root.end() && r->is_string()) {
            m = ks_robot_find(r->get<std::string>().c_str());
            if (!m) {
                std::string names;
                for (const ks_model *const *k = ks_robots; *k; k++) names += std::string(names.empty() ? "" : ", ") + (*k)->name;
                jsonf::Field(&*r, "robot", path).fail("a robot of firmware/robots/ (" + names + ")");
            }
        }
    } catch (const jsonf::Error &e) {
        throw TaskFileError(e.what());
    }
    if (!m) {  // no robot name: the full read says what is wrong with the field
        load_task_file(path);
        throw TaskFileError(path + ": robot: expected a robot name");
    }
    TaskFile t = load_task_file(path, m->n_joints, m->n_ees);
    for (size_t j = 0; j < t.start.size(); j++) {
        const ks_joint &jt = m->joints[j];
        if (t.start[j] >= jt.lower && t.start[j] <= jt.upper) continue;
        char b[200];
        std::snprintf(b, sizeof b, "start[%zu]: expected a position within the limits [%.6g, %.6g] of joint %s, got %.6g",
                      j, double(jt.lower), double(jt.upper), m->joint_names[j], double(t.start[j]));
        throw TaskFileError(path + ": " + b);
    }
    return t;
}

}  // namespace ks
