#include "task_upload.hpp"

#include <cmath>

#include "task_motion.hpp"

namespace ks::gw {

namespace {

void add(std::vector<ks_can_frame> &out, int rc, const ks_can_frame &f, const TaskFile &t, const char *what)
{
    if (rc != 0) throw TaskFileError(t.path + ": " + what + ": cannot be sent to the firmware (not finite or out of range)");
    out.push_back(f);
}

}  // namespace

std::vector<ks_can_frame> task_setup_frames(const TaskFile &t)
{
    const auto &g = t.task.grasps;
    if (g.empty() || g.size() > KS_LINK_MAX_EES)
        throw TaskFileError(t.path + ": ees: the host link carries 1.." + std::to_string(KS_LINK_MAX_EES) + " EEs, not " +
                            std::to_string(g.size()));
    std::vector<ks_can_frame> out;
    ks_can_frame f;
    ks_link_command mode{KS_LINK_CMD_SET_MODE, static_cast<uint8_t>(t.firmware.method == KS_METHOD_SUBBASE),
                         static_cast<uint8_t>(t.firmware.network), 0, 0.0f};
    add(out, ks_link_enc_command(&f, &mode), f, t, "firmware.method");
    const struct {
        uint8_t param;
        float value;
        const char *field;
    } params[] = {{KS_LINK_PARAM_MU, t.firmware.mu, "firmware.mu"},
                  {KS_LINK_PARAM_LAMBDA, t.firmware.lambda, "firmware.lambda"},
                  {KS_LINK_PARAM_SUBBASE_GAIN, t.firmware.subbase_gain, "firmware.subbase_gain"},
                  {KS_LINK_PARAM_NETWORK_ETA, t.firmware.network_eta, "firmware.network_eta"}};
    for (const auto &p : params) {
        ks_link_command c{KS_LINK_CMD_SET_PARAM, 0, 0, p.param, p.value};
        add(out, ks_link_enc_command(&f, &c), f, t, p.field);
    }
    for (size_t i = 0; i < g.size(); i++) {
        const std::string where = "ees[" + std::to_string(i) + "]";
        if (g[i].frame < 0 || g[i].frame >= KS_LINK_MAX_FRAMES)
            throw TaskFileError(t.path + ": " + where + ".frame: the host link carries object frames 0.." +
                                std::to_string(KS_LINK_MAX_FRAMES - 1) + ", not " + std::to_string(g[i].frame));
        const Eigen::Vector3d p = g[i].offset.translation(), rv = rotvec_of(g[i].offset.linear());
        const double v[KS_LINK_N_FIELDS] = {p.x(), p.y(), p.z(), rv.x(), rv.y(), rv.z()};
        for (uint8_t field = 0; field < KS_LINK_N_FIELDS; field++) {
            ks_link_task lt{static_cast<uint8_t>(i), static_cast<uint8_t>(g[i].frame), field,
                            static_cast<uint8_t>(g.size()), static_cast<float>(v[field])};
            add(out, ks_link_enc_task(&f, &lt), f, t, (where + ".grasp").c_str());
        }
    }
    return out;
}

bool TaskUploader::on_status(const ks_link_status &s, int64_t now)
{
    // A task the firmware already held when the gateway started may be another one: the first READY
    // gets this task file's setup whatever TaskReady says; later only a lost task is sent again.
    confirmed_ = sent_ && s.task_ready;
    if (s.state != KS_LINK_STATE_READY || confirmed_) return false;
    if (sent_ && now - sent_at_ < retry_us_) return false;
    sent_ = true;
    sent_at_ = now;
    return true;
}

}  // namespace ks::gw
