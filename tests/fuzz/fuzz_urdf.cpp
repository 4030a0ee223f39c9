// libFuzzer harness: the input is a URDF file for urdfgen (tools/urdfgen), read as urdfgen reads it:
// tinyxml and its own checks (read_raw), urdfdom and the model (build_model), then the C tables
// (model_to_c). A file is either refused with an InputError that names the element and the fix
// ("ELEMENT: what is wrong (how to fix)"), or gives a model the planner accepts: 1..KS_MAX_JOINTS joints
// with parents before them, unit axes, finite frames, lower < upper limits, positive speeds, and
// 1..KS_MAX_EES EEs on existing joints. Any other exception or a crash is a finding.
#include <cmath>
#include <string>

#include "fz_check.h"
#include "urdfgen.h"

extern "C" {
#include "ks_model.h"
}

namespace {

bool finite_frame(const Eigen::Isometry3d &t) { return t.matrix().allFinite(); }

void check(const urdfgen::GenModel &m)
{
    FZ_CHECK(urdfgen::is_c_identifier(m.name));
    FZ_CHECK(!m.joints.empty());
    FZ_CHECK(m.joints.size() <= KS_MAX_JOINTS);
    FZ_CHECK(!m.ees.empty() && m.ees.size() <= KS_MAX_EES);
    FZ_CHECK(m.task_dim == 3 || m.task_dim == 6);
    for (size_t j = 0; j < m.joints.size(); j++) {
        const urdfgen::GenJoint &g = m.joints[j];
        FZ_CHECK(g.parent >= -1 && g.parent < static_cast<int>(j));
        FZ_CHECK(finite_frame(g.origin) && std::fabs(g.axis.norm() - 1.0) < 1e-6);
        FZ_CHECK(std::isfinite(g.lower) && std::isfinite(g.upper) && g.lower < g.upper);
        FZ_CHECK(std::isfinite(g.velocity) && g.velocity > 0);
        FZ_CHECK(static_cast<float>(g.lower) < static_cast<float>(g.upper)); // still so in the float tables
    }
    for (const urdfgen::GenEe &e : m.ees)
        FZ_CHECK(e.parent >= -1 && e.parent < static_cast<int>(m.joints.size()) && finite_frame(e.offset));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const std::string xml(reinterpret_cast<const char *>(data), size);
    try {
        urdfgen::RawRobot raw = urdfgen::read_raw(xml);
        urdfgen::GenModel m = urdfgen::build_model(xml, raw, {});
        check(m);
        FZ_CHECK(!urdfgen::model_to_c(m, "fuzz.urdf").empty());
    } catch (const urdfgen::InputError &e) {
        const std::string what = e.what();
        FZ_CHECK(what.find(": ") != std::string::npos && what.back() == ')');
    }
    return 0;
}
