// kinsync-sim: runs the paper's scenarios and the task files on the planner core; writes logs and results.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "output.hpp"
#include "sim.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void usage(std::FILE *f)
{
    std::fprintf(f,
                 "usage: kinsync-sim [--scenario NAME|all | --task FILE] [--combination NAME|all]\n"
                 "                   [--joints MODEL] [--tau SECONDS] [--motion PROFILE] [--speed-limit RAD_S]\n"
                 "                   [--out DIR]\n"
                 "Runs the scenarios (three_arm_reach, and the task files carry, pliers, rudder, wrench of\n"
                 "host/tasks/, or of $KINSYNC_TASKS when set), or the task file FILE, with the planner\n"
                 "combinations (traditional, subbase, traditional+network, subbase+network, sync) and writes\n"
                 "DIR/<scenario>/<combination>[-VARIANT]/log.csv per run and DIR/results[-VARIANT].json\n"
                 "(default DIR: build/sim). MODEL: how the joints follow (ideal, lag, csp, lag-slow-arm,\n"
                 "csp-slow-arm; tools/sim/joint_model.hpp); PROFILE: every object frame's motion profile instead\n"
                 "of the task file's (triangle, minjerk, cosine); RAD_S: the sync method's joint speed limit\n"
                 "(0: the joints' own). VARIANT names what differs from the defaults, e.g. csp-slow-arm+minjerk.\n"
                 "A task phase is at most %d periods (its duration / sim.dt + 1).\n"
                 "Exit status: 0 done; 1 a run that fails or an output that cannot be written (the message\n"
                 "names it; a partial file is removed); 2 a bad option or task file (nothing is written).\n",
                 ks::kMaxTaskPeriods);
}

json synchrony_json(const ks::SynchronyMetrics &s)
{
    json arrival = json::array();
    for (const auto &v : s.arrival) arrival.push_back(v ? json(*v) : json(nullptr));
    json internal = nullptr;
    if (s.internal)
        internal = {{"max_mm", s.internal->max_mm}, {"rms_mm", s.internal->rms_mm}, {"max_mrad", s.internal->max_mrad},
                    {"rms_mrad", s.internal->rms_mrad}};
    return {{"arrival_periods", arrival},
            {"arrival_spread", s.arrival_spread ? json(*s.arrival_spread) : json(nullptr)},
            {"peak_joint_speed", s.peak_joint_speed},
            {"peak_joint_accel", s.peak_joint_accel},
            {"internal_error", internal}};
}

json metrics_json(const ks::RunMetrics &r)
{
    json ptt = json::array();
    for (const auto &v : r.periods_to_tol) ptt.push_back(v ? json(*v) : json(nullptr));
    return {{"periods", r.periods},
            {"reach_periods", r.reach_periods},
            {"reach_converged", r.reach_converged},
            {"rejected_periods", r.rejected},
            {"min_vel_scale", r.min_vel_scale},
            {"clamped_periods", r.clamped_periods},
            {"periods_to_1e-3", ptt},
            {"max_pos_err_m", r.max_pos_err},
            {"max_rot_err_rad", r.max_rot_err},
            {"max_velocity_error_gap", r.max_velocity_error_gap},
            {"synchrony", synchrony_json(r.synchrony)}};
}

}  // namespace

int main(int argc, char **argv)
{
    std::string scenario = "all", combination = "all", out = "build/sim", task_file;
    std::optional<ks::MotionProfile> motion;
    float speed_limit = 0.0f;
    ks::JointModel jm;
    for (int a = 1; a < argc; a++) {
        std::string opt = argv[a];
        auto value = [&]() -> std::string {
            if (a + 1 >= argc) {
                std::fprintf(stderr, "kinsync-sim: %s needs a value\n", opt.c_str());
                std::exit(2);
            }
            return argv[++a];
        };
        if (opt == "--scenario") scenario = value();
        else if (opt == "--task") task_file = value();
        else if (opt == "--combination") combination = value();
        else if (opt == "--out") out = value();
        else if (opt == "--motion") {
            std::string v = value();
            ks::MotionProfile mp;
            if (!ks::parse_motion_profile(v, mp)) {
                std::fprintf(stderr, "kinsync-sim: --motion takes triangle, minjerk or cosine, not '%s'\n", v.c_str());
                return 2;
            }
            motion = mp;
        } else if (opt == "--speed-limit") {
            std::string v = value();
            char *end = nullptr;
            speed_limit = std::strtof(v.c_str(), &end);
            if (end == v.c_str() || *end != '\0' || !(speed_limit >= 0.0f && speed_limit <= 100.0f)) {
                std::fprintf(stderr, "kinsync-sim: --speed-limit '%s' is not a joint speed in [0, 100] rad/s\n", v.c_str());
                return 2;
            }
        }
        else if (opt == "--tau") {
            std::string v = value();
            char *end = nullptr;
            jm.tau = std::strtod(v.c_str(), &end);
            if (end == v.c_str() || *end != '\0' || !(jm.tau > 0.0 && jm.tau <= 10.0)) {
                std::fprintf(stderr, "kinsync-sim: --tau '%s' is not a time constant in (0, 10] s\n", v.c_str());
                return 2;
            }
        }
        else if (opt == "--joints") {
            std::string v = value();
            if (!ks::parse_joint_model(v, jm)) {
                std::fprintf(stderr, "kinsync-sim: --joints takes ideal, lag, csp, lag-slow-arm or csp-slow-arm, not '%s'\n",
                             v.c_str());
                return 2;
            }
        } else if (opt == "--help" || opt == "-h") {
            usage(stdout);
            return 0;
        } else {
            std::fprintf(stderr, "kinsync-sim: unknown option '%s'\n", opt.c_str());
            usage(stderr);
            return 2;
        }
    }
    if (!task_file.empty() && scenario != "all") {
        std::fprintf(stderr, "kinsync-sim: give --scenario or --task, not both\n");
        return 2;
    }
    std::vector<ks::Scenario> scenarios;
    try {
        scenarios = task_file.empty() ? ks::all_scenarios() : std::vector<ks::Scenario>{ks::task_scenario(task_file)};
        for (auto &sc : scenarios) {
            ks::task_periods(sc);  // refused before anything runs
            if (motion)
                for (auto &f : sc.task.frames) f.profile = *motion;
            sc.params.sync.speed_limit = speed_limit;
        }
    } catch (const ks::TaskFileError &e) {
        std::fprintf(stderr, "kinsync-sim: %s\n", e.what());
        return 2;
    }
    std::vector<std::pair<ks::Scenario, ks::Combination>> todo;
    for (const auto &sc : scenarios)
        for (const auto &c : ks::combinations())
            if ((scenario == "all" || scenario == sc.name) && (combination == "all" || combination == c.name))
                todo.emplace_back(sc, c);
    if (todo.empty()) {
        std::fprintf(stderr, "kinsync-sim: no scenario '%s' with combination '%s' (see --help)\n", scenario.c_str(),
                     combination.c_str());
        return 2;
    }

    json runs = json::array();
    const std::string joints = jm.name();
    std::string variant = joints == "ideal" ? "" : joints;
    if (motion) variant += (variant.empty() ? "" : "+") + std::string(ks::motion_profile_name(*motion));
    if (speed_limit > 0.0f) {
        std::ostringstream v;
        v << (variant.empty() ? "speed" : "+speed") << speed_limit;
        variant += v.str();
    }
    for (size_t n = 0; n < todo.size(); n++) {
        const auto &[sc, c] = todo[n];
        fs::path dir = fs::path(out) / sc.name / (variant.empty() ? c.name : c.name + "-" + variant);
        auto t0 = std::chrono::steady_clock::now();
        ks::RunMetrics r;
        try {
            ks::make_output_dir(dir);
            std::FILE *csv = ks::open_output(dir / "log.csv");
            try {
                r = ks::run(sc, c, jm, csv);
            } catch (const std::runtime_error &) {
                std::fclose(csv);
                throw;
            }
            ks::close_output(csv, dir / "log.csv");
        } catch (const std::runtime_error &e) {  // OutputError, or a scenario the planner refuses
            std::fprintf(stderr, "kinsync-sim: %s\n", e.what());
            return 1;
        }
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("sim [%zu/%zu] %-16s %-20s %s joints: %d periods (reach %d%s), %.2f s\n", n + 1, todo.size(),
                    sc.name.c_str(), c.name.c_str(), joints.c_str(), r.periods, r.reach_periods,
                    r.reach_converged ? "" : ", NOT converged", secs);
        std::fflush(stdout);
        runs.push_back({{"scenario", sc.name},
                        {"robot", sc.robot},
                        {"combination", c.name},
                        {"joints", joints},
                        {"motion", motion ? json(ks::motion_profile_name(*motion)) : json("task file")},
                        {"speed_limit", speed_limit},
                        {"dt", sc.params.dt},
                        {"char_length", sc.params.char_length},
                        {"log", (dir / "log.csv").string()},
                        {"metrics", metrics_json(r)}});
    }
    fs::path res = fs::path(out) / (variant.empty() ? "results.json" : "results-" + variant + ".json");
    try {
        ks::write_output(res, runs.dump(2) + "\n");
    } catch (const ks::OutputError &e) {
        std::fprintf(stderr, "kinsync-sim: %s\n", e.what());
        return 1;
    }
    std::printf("sim: results in %s\n", res.c_str());
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        std::fprintf(stderr, "kinsync-sim: cannot write the standard output: %s\n", std::strerror(errno));
        return 1;
    }
    return 0;
}
