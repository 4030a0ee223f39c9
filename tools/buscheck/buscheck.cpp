// kinsync-buscheck: judges a rig run from its candump log alone, independently of what the firmware
// reports about itself: drives enabled, periods run, bus load, final EE errors from the drives' own
// position feedback (FK of the last TPDOs against the task's targets), commands within joint limits,
// and for a silenced drive how many periods the firmware took to HOLD and whether it moved afterwards.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "scenarios.hpp"

extern "C" {
#include "ks_cia.h"
#include "ks_counts.h"
#include "ks_kin.h"
#include "ks_link.h"
#include "ks_robots.h"
}

namespace {

struct Options {
    std::string log, task = "carry", out;
    int silenced = 0;           // node silenced during the run, 0: none
    double max_pos = -1, max_rot = -1;  // final EE error bounds (m, rad); < 0: not checked
    int hold_within = -1;       // with --silenced: periods allowed until HOLD
    std::string final_state;    // expected last FW_STATUS state name, empty: not checked
};

[[noreturn]] void usage_exit(const char *why)
{
    if (why) std::fprintf(stderr, "kinsync-buscheck: %s\n", why);
    std::fprintf(why ? stderr : stdout,
                 "usage: kinsync-buscheck --log CANDUMP.LOG [--task NAME] [--out FILE.json]\n"
                 "         [--max-pos-err M] [--max-rot-err RAD] [--final-state NAME]\n"
                 "         [--silenced NODE --hold-within PERIODS]\n"
                 "Reads a candump -L log of the dual_arm_13 rig and checks it; prints JSON (also to --out).\n"
                 "NAME: a task file host/tasks/NAME.json (carry, the default, pliers, rudder, wrench).\n"
                 "Exit status: 0 every given check holds, 1 a check failed, 2 bad usage or unreadable log.\n");
    std::exit(why ? 2 : 0);
}

double number(const char *opt, const char *v)
{
    char *end;
    double x = std::strtod(v, &end);
    if (*v == '\0' || *end != '\0' || !std::isfinite(x)) {
        std::string why = std::string(opt) + " takes a number, not '" + v + "'";
        usage_exit(why.c_str());
    }
    return x;
}

Options parse(int argc, char **argv)
{
    Options o;
    for (int a = 1; a < argc; a++) {
        std::string opt = argv[a];
        if (opt == "--help" || opt == "-h") usage_exit(nullptr);
        if (a + 1 >= argc) usage_exit((opt + " needs a value").c_str());
        const char *v = argv[++a];
        if (opt == "--log") o.log = v;
        else if (opt == "--task") o.task = v;
        else if (opt == "--out") o.out = v;
        else if (opt == "--silenced") o.silenced = static_cast<int>(number(argv[a - 1], v));
        else if (opt == "--max-pos-err") o.max_pos = number(argv[a - 1], v);
        else if (opt == "--max-rot-err") o.max_rot = number(argv[a - 1], v);
        else if (opt == "--hold-within") o.hold_within = static_cast<int>(number(argv[a - 1], v));
        else if (opt == "--final-state") o.final_state = v;
        else usage_exit(("unknown option '" + opt + "'").c_str());
    }
    if (o.log.empty()) usage_exit("--log is required");
    if (o.silenced < 0 || o.silenced > KS_BUS_MAX_NODE) usage_exit("--silenced takes a node 1..24");
    if ((o.silenced > 0) != (o.hold_within >= 0)) usage_exit("--silenced and --hold-within go together");
    return o;
}

struct Frame {
    double t;
    ks_can_frame f;
};

// One candump -L line "(SEC.USEC) IF ID#DATA"; false for anything else (remote, FD or error frames).
bool parse_line(const std::string &line, Frame &fr)
{
    char ifname[32], body[64];
    if (std::sscanf(line.c_str(), " (%lf) %31s %63s", &fr.t, ifname, body) != 3) return false;
    const char *hash = std::strchr(body, '#');
    if (!hash || hash[1] == 'R' || hash[1] == '#') return false;
    std::memset(&fr.f, 0, sizeof fr.f);
    fr.f.id = static_cast<uint32_t>(std::strtoul(std::string(body, static_cast<size_t>(hash - body)).c_str(), nullptr, 16));
    size_t n = std::strlen(hash + 1);
    if (n % 2 || n > 16) return false;
    fr.f.dlc = static_cast<uint8_t>(n / 2);
    for (size_t k = 0; k < n / 2; k++) fr.f.data[k] = static_cast<uint8_t>(std::stoul(std::string(hash + 1 + 2 * k, 2), nullptr, 16));
    return true;
}

uint8_t node_of(uint32_t id)
{
    uint32_t base = id & 0x780u, node = id & 0x7Fu;
    bool drive_id = base == KS_ID_EMCY || base == KS_ID_TPDO1 || base == KS_ID_SDO_TX || base == KS_ID_HEARTBEAT;
    return drive_id && node >= 1 && node <= KS_BUS_MAX_NODE ? static_cast<uint8_t>(node) : 0;
}

struct Json {
    std::ostringstream s;
    bool first = true;
    template <class T> void put(const char *key, const T &v)
    {
        s << (first ? "{" : ",") << "\n  \"" << key << "\": " << v;
        first = false;
    }
    void str(const char *key, const std::string &v) { put(key, "\"" + v + "\""); }
    std::string done() { return s.str() + "\n}\n"; }
};

std::string list(const std::vector<double> &v)
{
    std::ostringstream s;
    s << "[";
    for (size_t k = 0; k < v.size(); k++) s << (k ? ", " : "") << v[k];
    return s.str() + "]";
}

}  // namespace

int main(int argc, char **argv)
{
    Options o = parse(argc, argv);
    const ks_model *m = ks_robot_find("dual_arm_13");
    ks::Scenario task;
    try {
        task = ks::task_scenario(ks::task_path(o.task));
    } catch (const ks::TaskFileError &e) {
        usage_exit(("task '" + o.task + "': " + e.what()).c_str());
    }
    if (task.robot != m->name) usage_exit(("task '" + o.task + "' is for " + task.robot + ", not " + m->name).c_str());
    const ks::Scenario *sc = &task;
    std::ifstream in(o.log);
    if (!in) {
        std::fprintf(stderr, "kinsync-buscheck: cannot read %s\n", o.log.c_str());
        return 2;
    }

    std::map<std::string, long> kinds;
    long frames = 0, syncs = 0, run_periods = 0, limit_violations = 0;
    double t_first = 0, t_last = 0;
    std::vector<int32_t> last_pos(m->n_joints, 0);
    std::vector<bool> have_pos(m->n_joints, false), enabled(m->n_joints, false);
    std::string state = "none", fault_reason = "none";
    int fault_node = 0;
    // silenced drive: SYNCs since its last frame, and the hold seen after it
    long syncs_at_silence = -1, periods_to_hold = -1, rpdo_after_hold = 0;
    int32_t held_target = 0, max_move_after_hold = 0;
    bool hold_seen = false;
    std::string line;
    std::vector<Frame> all_frames;
    while (std::getline(in, line)) {
        Frame fr;
        if (!parse_line(line, fr)) continue;
        all_frames.push_back(fr);
    }
    if (all_frames.empty()) {
        std::fprintf(stderr, "kinsync-buscheck: %s holds no CAN frames\n", o.log.c_str());
        return 2;
    }
    size_t last_of_silenced = 0;
    for (size_t k = 0; k < all_frames.size(); k++)
        if (o.silenced && node_of(all_frames[k].f.id) == o.silenced) last_of_silenced = k;

    for (size_t k = 0; k < all_frames.size(); k++) {
        const ks_can_frame &f = all_frames[k].f;
        if (frames++ == 0) t_first = all_frames[k].t;
        t_last = all_frames[k].t;
        bool after_silence = o.silenced && k > last_of_silenced;
        uint8_t node;
        ks_pdo p;
        ks_link_status st;
        ks_link_fault fl;
        if (f.id == KS_ID_SYNC) {
            kinds["sync"]++;
            syncs++;
            if (after_silence && !hold_seen) syncs_at_silence++;
        } else if (ks_dec_pdo(&f, KS_ID_TPDO1, &node, &p) == 0) {
            kinds["tpdo"]++;
            if (node <= m->n_joints) {
                last_pos[node - 1] = p.position;
                have_pos[node - 1] = true;
                if ((p.word & 0x6Fu) == 0x27u) enabled[node - 1] = true;  // CiA 402 operation enabled
            }
        } else if (ks_dec_pdo(&f, KS_ID_RPDO1, &node, &p) == 0) {
            kinds["rpdo"]++;
            if (node <= m->n_joints) {
                const ks_joint &jt = m->joints[node - 1];
                float q = ks_from_counts(p.position, jt.type == KS_JOINT_PRISMATIC);
                if (q < jt.lower - 1e-4f || q > jt.upper + 1e-4f) limit_violations++;
                // against the last target before the HOLD; a disabling RPDO (shutdown: controlword
                // without enable operation) moves nothing
                if (node == o.silenced && !hold_seen) held_target = p.position;
                if (hold_seen && node == o.silenced && (p.word & 0x0Fu) == 0x0Fu) {
                    rpdo_after_hold++;
                    max_move_after_hold = std::max(max_move_after_hold, std::abs(p.position - held_target));
                }
            }
        } else if (ks_link_dec_status(&f, &st) == 0) {
            kinds["fw_status"]++;
            state = ks_link_state_name(st.state);
            if (st.state == KS_LINK_STATE_RUN) run_periods++;
            if (after_silence && !hold_seen && st.state == KS_LINK_STATE_HOLD) {
                hold_seen = true;
                periods_to_hold = syncs_at_silence + 1;
            }
        } else if (ks_link_dec_fault(&f, &fl) == 0) {
            kinds["fw_fault"]++;
            fault_reason = ks_link_reason_name(fl.reason);
            fault_node = fl.node;
        } else if (f.id >= KS_ID_LINK_COMMAND && f.id <= KS_ID_FW_FAULT) {
            kinds["host_link"]++;
        } else if ((f.id & 0x780u) == KS_ID_HEARTBEAT) {
            kinds["heartbeat"]++;
        } else if ((f.id & 0x780u) == KS_ID_SDO_TX || (f.id & 0x780u) == KS_ID_SDO_RX) {
            kinds["sdo"]++;
        } else {
            kinds["other"]++;
        }
    }

    // Final EE errors from the drives' last reported positions.
    std::vector<float> q(m->n_joints);
    bool all_pos = true, all_enabled = true;
    for (int j = 0; j < m->n_joints; j++) {
        q[j] = ks_from_counts(last_pos[j], m->joints[j].type == KS_JOINT_PRISMATIC);
        all_pos = all_pos && have_pos[j];
        all_enabled = all_enabled && enabled[j];
    }
    ks_kin kin;
    ks_fk(m, q.data(), &kin);
    std::vector<double> pos_err, rot_err;
    for (int i = 0; i < m->n_ees; i++) {
        Eigen::Isometry3d want = sc->task.target(i, 0.0);
        Eigen::Vector3d p(kin.ee[i].p[0], kin.ee[i].p[1], kin.ee[i].p[2]);
        Eigen::Matrix3d r;
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) r(a, b) = kin.ee[i].r[3 * a + b];
        pos_err.push_back((p - want.translation()).norm());
        rot_err.push_back(ks::rotvec_of(want.linear().transpose() * r).norm());
    }

    std::vector<std::string> failures;
    auto need = [&](bool ok, const std::string &what) {
        if (!ok) failures.push_back(what);
    };
    need(all_pos, "a drive never sent its position (TPDO)");
    need(all_enabled, "a drive never reported Operation Enabled");
    need(limit_violations == 0, std::to_string(limit_violations) + " commands outside the joint limits");
    for (int i = 0; i < m->n_ees; i++) {
        if (o.max_pos >= 0) need(pos_err[i] <= o.max_pos, "EE" + std::to_string(i + 1) + " position error above bound");
        if (o.max_rot >= 0) need(rot_err[i] <= o.max_rot, "EE" + std::to_string(i + 1) + " rotation error above bound");
    }
    if (!o.final_state.empty()) need(state == o.final_state, "last firmware state " + state + ", wanted " + o.final_state);
    if (o.silenced) {
        need(hold_seen, "no HOLD after drive " + std::to_string(o.silenced) + " went silent");
        need(!hold_seen || periods_to_hold <= o.hold_within, "HOLD took " + std::to_string(periods_to_hold) + " periods");
        need(fault_reason == "drive_silent" && fault_node == o.silenced, "fault frame says " + fault_reason + " node " + std::to_string(fault_node));
        need(max_move_after_hold == 0, "the silenced drive was commanded to move after the HOLD");
    }

    double span = t_last - t_first;
    Json j;
    j.put("frames", frames);
    j.put("duration_s", span);
    j.put("frames_per_s", span > 0 ? static_cast<double>(frames) / span : 0.0);
    j.put("periods", syncs);
    j.put("run_periods", run_periods);
    std::ostringstream k;
    k << "{";
    for (auto it = kinds.begin(); it != kinds.end(); ++it) k << (it == kinds.begin() ? "" : ", ") << "\"" << it->first << "\": " << it->second;
    j.put("frames_by_kind", k.str() + "}");
    j.put("drives_enabled", all_enabled ? "true" : "false");
    j.put("commands_outside_limits", limit_violations);
    j.put("final_pos_err_m", list(pos_err));
    j.put("final_rot_err_rad", list(rot_err));
    j.str("final_state", state);
    j.str("last_fault", fault_reason);
    j.put("last_fault_node", fault_node);
    if (o.silenced) {
        j.put("periods_to_hold", periods_to_hold);
        j.put("rpdos_to_silenced_after_hold", rpdo_after_hold);
        j.put("silenced_target_moved_counts", max_move_after_hold);
    }
    std::ostringstream fl;
    fl << "[";
    for (size_t n = 0; n < failures.size(); n++) fl << (n ? ", " : "") << "\"" << failures[n] << "\"";
    j.put("failures", fl.str() + "]");
    std::string text = j.done();
    std::fputs(text.c_str(), stdout);
    if (!o.out.empty()) std::ofstream(o.out) << text;
    for (const auto &w : failures) std::fprintf(stderr, "kinsync-buscheck: FAIL %s\n", w.c_str());
    return failures.empty() ? 0 : 1;
}
