// libFuzzer harness: the input is a task file (host/common/task_file.cpp, docs/tasks.md), read as the
// tools read it: load_task_file alone and load_task_for_robot. A file is either refused with a
// TaskFileError that names the file first ("<file>: <field>: ..."), or accepted with every value inside
// the range docs/tasks.md gives it, so that the planner and the firmware take it (ks_params_check, the
// firmware's gain ranges). Any other exception or a crash is a finding.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "fz_check.h"
#include "task_file.hpp"

extern "C" {
#include "ks_link.h"
#include "ks_model.h"
}

namespace {

std::string path;

bool finite_pose(const Eigen::Isometry3d &t) { return t.matrix().allFinite(); }

void check(const ks::TaskFile &t, int robot_joints, int robot_ees)
{
    FZ_CHECK(!t.name.empty() && !t.robot.empty());
    FZ_CHECK(!t.task.frames.empty() && t.task.frames.size() <= KS_LINK_MAX_FRAMES);
    FZ_CHECK(!t.task.grasps.empty() && t.task.grasps.size() <= KS_MAX_EES);
    FZ_CHECK(robot_ees == 0 || t.task.grasps.size() == static_cast<size_t>(robot_ees));
    FZ_CHECK(!t.start.empty() && t.start.size() <= KS_MAX_JOINTS);
    FZ_CHECK(robot_joints == 0 || t.start.size() == static_cast<size_t>(robot_joints));
    for (const ks::Grasp &g : t.task.grasps) {
        FZ_CHECK(g.frame >= 0 && static_cast<size_t>(g.frame) < t.task.frames.size());
        FZ_CHECK(finite_pose(g.offset));
    }
    for (const ks::FrameMotion &f : t.task.frames)
        FZ_CHECK(finite_pose(f.start) && f.axis.allFinite() && std::isfinite(f.rot_rate) && f.lin_vel.allFinite() &&
                 std::isfinite(f.period) && f.period >= 0);
    for (float q : t.start) FZ_CHECK(std::isfinite(q));
    FZ_CHECK(std::isfinite(t.task.duration) && t.task.duration > 0);
    FZ_CHECK(t.rate_hz > 0 && t.rate_hz <= 1000);
    FZ_CHECK(std::isfinite(t.reach_tol) && t.reach_tol > 0 && t.reach_periods_max >= 1);
    FZ_CHECK(ks_params_check(&t.sim_params) == KS_OK);
    const ks::FirmwareGains &g = t.firmware;
    FZ_CHECK(g.mu > 0 && g.mu < 1 && g.lambda > 0 && std::isfinite(g.lambda));
    FZ_CHECK(g.subbase_gain >= 0 && std::isfinite(g.subbase_gain) && g.network_eta >= 0 && g.network_eta < 1);
}

// The error names the file first, then what is wrong.
void check_error(const ks::TaskFileError &e)
{
    const std::string what = e.what();
    FZ_CHECK(what.compare(0, path.size() + 2, path + ": ") == 0 && what.size() > path.size() + 2);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***)
{
    const char *tmp = std::getenv("TMPDIR");
    path = std::string(tmp && *tmp ? tmp : "/tmp") + "/kinsync-fuzz-task-" + std::to_string(getpid()) + ".json";
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *f = std::fopen(path.c_str(), "wb");
    FZ_CHECK(f != nullptr);
    FZ_CHECK(std::fwrite(data, 1, size, f) == size);
    std::fclose(f);
    try {
        check(ks::load_task_file(path), 0, 0);
    } catch (const ks::TaskFileError &e) {
        check_error(e);
    }
    try {
        ks::TaskFile t = ks::load_task_for_robot(path);
        FZ_CHECK(!t.robot.empty());
        check(t, static_cast<int>(t.start.size()), static_cast<int>(t.task.grasps.size()));
    } catch (const ks::TaskFileError &e) {
        check_error(e);
    }
    return 0;
}
