"""The fault sweep's table (tests/hil/fault_sweep.sh) from its logs: for each injection whether the right
hold (or refusal) came within its documented bound, with its reason on LCM FAULTS, and RUN again after
the documented recovery; per fault kind: injections, detected, latency max in periods, recovered.

Inputs: the scenario's record (sweep.tsv: index, kind, node, EMCY code, the instant of the injection and
of its recovery, CLOCK_REALTIME s), its candump log and its LCM log; candump's and the LCM log's
timestamps are CLOCK_REALTIME too. Latencies are counted in SYNCs on the bus from the fault's first trace
there (below) to the FW_FAULT of the hold; the gateway's refusal of a non-finite pose, which the firmware
never sees, in periods of LCM log time from the bad OBJECT_POSES to the gateway's FAULTS event.
"""
import bisect
import math

from candump_log import Dbc, frames
from lcm_log import decode

SYNC, FW_STATUS, FW_FAULT, POSE_X, POSE_STAMP = 0x080, 0x6A0, 0x6A3, 0x690, 0x693
EMCY, TPDO1, SDO_TX, HEARTBEAT = 0x080, 0x180, 0x580, 0x700
NODES = range(1, 25)
FAULT_BIT = 0x0008  # CiA 402 statusword bit 3

# kind: (what is injected, the expected outcome, where the latency starts, bound key, how RUN comes back)
KINDS = {
    "drive_silent": ("jointsim silence NODE", "drive_silent", "the drive's last frame", "silent",
                     "restore NODE; start"),
    "heartbeat_lost": ("jointsim noheartbeat NODE", "heartbeat_lost", "the drive's last heartbeat", "heartbeat",
                       "restore NODE; start"),
    "emcy": ("jointsim emcy NODE CODE", "emcy", "the EMCY frame", "period", "restore NODE; fault_reset; start"),
    "drive_fault": ("jointsim fault NODE", "drive_fault", "the first TPDO1 with statusword bit 3", "period",
                    "fault_reset; start"),
    "stale_poses": ("pose source SIGSTOP", "target_stale", "the last pose on the bus", "stale",
                    "SIGCONT: RUN by itself"),
    "nonfinite_pose": ("OBJECT_POSES with x NaN", "gateway: lcm_not_finite", "the bad OBJECT_POSES", "gateway",
                       "none: the firmware never sees it and stays in RUN"),
    "jumping_pose": ("OBJECT_POSES 0.5 m off", "target_invalid", "the jumped pose on the bus", "period",
                     "start"),
    "host_link_lost": ("gateway SIGSTOP", "target_stale", "the last pose on the bus", "stale",
                       "SIGCONT: RUN by itself"),
    "gateway_killed": ("gateway SIGKILL, started again", "target_stale", "the last pose on the bus", "stale",
                       "the new gateway's poses: RUN by itself"),
    "vision_killed": ("pose source SIGKILL, started again", "target_stale", "the last pose on the bus", "stale",
                      "the new source's poses: RUN by itself"),
}
NODE_KINDS = ("drive_silent", "heartbeat_lost", "emcy", "drive_fault")
STALE_KINDS = ("stale_poses", "host_link_lost", "gateway_killed", "vision_killed")


def bounds(rate_hz, silent_periods, heartbeat_ms, pose_timeout_ms):
    """Periods from a fault's first trace on the bus to its hold, by the firmware's documented rules
    (docs/firmware.md): a silent drive after silent_periods periods without its TPDO1; a lost heartbeat
    at the first poll past the timeout (polls come at least once a period), held at the next plan; a
    stale pose at the first SYNC past the timeout; a drive's fault bit, EMCY or a jumped pose at the plan
    after it arrives. The gateway refuses a bad pose as it takes it in: a gateway slower than the pose
    timeout would hold the firmware on stale poses anyway. The stale bound holds for SYNCs on time: a
    late one can add one, so a stale hold is judged by the rule itself (stale_rule)."""
    p_ms = 1000.0 / rate_hz
    return {"silent": silent_periods, "heartbeat": math.ceil(heartbeat_ms / p_ms) + 2,
            "stale": math.ceil(pose_timeout_ms / p_ms) + 1, "period": 1,
            "gateway": math.ceil(pose_timeout_ms / p_ms)}


def read_record(path):
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            c = line.rstrip("\n").split("\t")
            if len(c) != 6 or c[1] not in KINDS:
                raise ValueError(f"{path}:{n}: not 'index kind node code t_inject t_recover': {line.strip()!r}")
            rows.append({"index": int(c[0]), "kind": c[1], "node": int(c[2]), "code": int(c[3]),
                         "t_inject": float(c[4]), "t_recover": float(c[5])})
    return rows


class Bus:
    """The frames of a candump log the sweep needs, by id, with their times."""

    def __init__(self, candump, repo):
        self.dbc = Dbc(repo)
        ids = {SYNC, FW_STATUS, FW_FAULT, POSE_X, POSE_STAMP} | {base + n for base in (EMCY, TPDO1, SDO_TX, HEARTBEAT)
                                                      for n in NODES}
        self.by_id = {}
        for t, can_id, data in frames(candump, ids):
            self.by_id.setdefault(can_id, []).append((t, data))
        self.syncs = [t for t, _ in self.by_id.get(SYNC, [])]

    def of(self, can_id, t0, t1):
        """(time, decoded signals) of the frames with this id in [t0, t1)."""
        return [(t, self.dbc.decode(can_id, d)) for t, d in self.by_id.get(can_id, []) if t0 <= t < t1]

    def times(self, ids, t0, t1):
        return sorted(t for i in ids for t, _ in self.by_id.get(i, []) if t0 <= t < t1)

    def syncs_between(self, t0, t1):
        """SYNCs in (t0, t1]."""
        return bisect.bisect_right(self.syncs, t1) - bisect.bisect_right(self.syncs, t0)


class Lcm:
    """FAULTS, PLANNER_STATUS and OBJECT_POSES of the LCM log, each as (log time s, message); the log's
    damaged stretches (skipped) in damage."""

    CHANNELS = ("FAULTS", "PLANNER_STATUS", "OBJECT_POSES")

    def __init__(self, lcmlog, build):
        self.damage = []
        msgs, _, _ = decode(lcmlog, build, self.damage)
        self.msgs = {ch: [(utime * 1e-6, m) for utime, m in msgs[ch]] for ch in self.CHANNELS}

    def between(self, channel, t0, t1):
        return [(t, m) for t, m in self.msgs[channel] if t0 <= t < t1]


def onset(kind, inj, bus, lcm, t0, t_hold):
    """(time of the fault's first trace, what it is) or (None, why not found)."""
    n = inj["node"]
    if kind == "drive_silent":
        ts = bus.times([TPDO1 + n, HEARTBEAT + n, EMCY + n, SDO_TX + n], t0 - 1.0, t_hold)
        return (ts[-1], None) if ts else (None, f"no frame of node {n} before the hold")
    if kind == "heartbeat_lost":
        ts = bus.times([HEARTBEAT + n], t0 - 1.0, t_hold)
        return (ts[-1], None) if ts else (None, f"no heartbeat of node {n} before the hold")
    if kind == "emcy":
        e = [t for t, s in bus.of(EMCY + n, t0, t_hold) if s["EMCY_ErrorCode"] == inj["code"]]
        return (e[0], None) if e else (None, f"no EMCY 0x{inj['code']:04X} of node {n} before the hold")
    if kind == "drive_fault":
        f = [t for t, s in bus.of(TPDO1 + n, t0, t_hold) if s["Statusword"] & FAULT_BIT]
        return (f[0], None) if f else (None, f"no TPDO1 of node {n} with the fault bit before the hold")
    if kind == "jumping_pose":
        ours = [m for _, m in lcm.between("OBJECT_POSES", t0, t_hold) if m.source == "fault_sweep"]
        if not ours:
            return None, "the jumped OBJECT_POSES is not in the LCM log"
        x = ours[0].frames[0].position[0]
        seqs = [s["Seq"] for _, s in bus.of(POSE_X, t0, t_hold) if s["FrameId"] == 0 and abs(s["PosX"] - x) < 2e-6]
        if not seqs:
            return None, f"the gateway never sent the jumped pose (x {x:.6f} m) on the bus"
        st = [t for t, s in bus.of(POSE_STAMP, t0, t_hold) if s["FrameId"] == 0 and s["Seq"] == seqs[0]]
        return (st[0], None) if st else (None, "the jumped pose's LINK_POSE_STAMP never came")
    ts = bus.times([POSE_STAMP], t0 - 1.0, t_hold)  # the stale kinds
    return (ts[-1], None) if ts else (None, "no pose on the bus before the hold")


def stale_rule(bus, t_hold, timeout_us):
    """(the newest pose's age in ms at the SYNC before the hold and at the hold's, None when the hold came
    at the first SYNC at which it was older than the timeout, else what was wrong). Ages on the firmware's
    clock: the periods' FW_STATUS TimeUs against the pose's StampUs."""
    poses = bus.of(POSE_STAMP, t_hold - 10.0, t_hold)
    before = bus.of(FW_STATUS, t_hold - 10.0, t_hold)
    after = bus.of(FW_STATUS, t_hold, t_hold + 10.0)
    if not poses or not before or not after:
        return None, "no pose or no FW_STATUS around the hold"
    stamp = poses[-1][1]["StampUs"]

    def age(status):  # signed: the period may have begun before the pose's stamp
        return ((status["TimeUs"] - stamp + (1 << 31)) % (1 << 32)) - (1 << 31)

    held, prev = age(after[0][1]), age(before[-1][1])
    ages = [round(prev / 1e3, 1), round(held / 1e3, 1)]
    if held > timeout_us and prev <= timeout_us:
        return ages, None
    return ages, (f"held at a SYNC {held / 1e3:.1f} ms after the newest pose's stamp, the one before at "
            f"{prev / 1e3:.1f} ms (the first past {timeout_us / 1e3:.0f} ms must hold)")


def first_run(lcm, t0, t1):
    runs = [t for t, m in lcm.between("PLANNER_STATUS", t0, t1) if m.state_name == "run"]
    return runs[0] if runs else None


def judge_hold(inj, bus, lcm, t1, bound, timeout_us):
    """One injection that must hold the firmware: the first FW_FAULT after it, its reason (and node, EMCY
    code) on the bus and on LCM, the latency, RUN again after the recovery."""
    kind, t0 = inj["kind"], inj["t_inject"]
    want = KINDS[kind][1]
    r = {"detected": False, "recovered": False, "latency_periods": None, "problems": []}
    holds = bus.of(FW_FAULT, t0, t1)
    if not holds:
        r["problems"].append(f"no FW_FAULT after the injection (wanted {want})")
        return r, []
    t_hold, f = holds[0]
    r["hold"] = {"reason": f["Reason"], "node": f["Node"], "emcy_code": f["EmcyCode"], "period": f["Detail"],
                 "after_s": round(t_hold - t0, 3)}
    right = f["Reason"] == want
    if kind in NODE_KINDS:
        right = right and f["Node"] == inj["node"]
    if kind == "emcy":
        right = right and f["EmcyCode"] == inj["code"]
    if not right:
        r["problems"].append(f"held for {f['Reason']} node {f['Node']} EMCY 0x{f['EmcyCode']:04X}, wanted {want}")
    start, why = onset(kind, inj, bus, lcm, t0, t_hold)
    if start is None:
        r["problems"].append(why)
    else:
        r["latency_periods"] = bus.syncs_between(start, t_hold)
    if kind in STALE_KINDS:
        r["stale_ages_ms"], late = stale_rule(bus, t_hold, timeout_us)
    elif start is not None and r["latency_periods"] > bound:
        late = f"held {r['latency_periods']} periods after {KINDS[kind][2]}, bound {bound}"
    else:
        late = None
    if late:
        r["problems"].append(late)
    if kind == "gateway_killed":  # no gateway ran to relay the FW_FAULT: the new one's PLANNER_STATUS says it
        seen = [m for _, m in lcm.between("PLANNER_STATUS", t_hold, t1) if m.state_name == "hold"]
        on_lcm = bool(seen) and seen[0].reason_name == want
        r["on_lcm"] = "PLANNER_STATUS of the new gateway" if on_lcm else None
    else:
        on_lcm = any(m.source == "firmware" and m.reason_name == f["Reason"] and m.detail == f["Detail"]
                     for _, m in lcm.between("FAULTS", t0, t1))
        r["on_lcm"] = "FAULTS" if on_lcm else None
    if not on_lcm:
        r["problems"].append("the hold's reason is not on LCM")
    r["detected"] = right and on_lcm and start is not None and not late
    t_run = first_run(lcm, max(t_hold, inj["t_recover"]), t1)
    r["recovered"] = t_run is not None
    if t_run is None:
        r["problems"].append("no RUN after the recovery")
    else:
        r["run_after_recovery_s"] = round(t_run - inj["t_recover"], 3)
    return r, holds[1:]


def judge_refusal(inj, lcm, bus, t1, bound_periods, period_s):
    """The non-finite pose: the gateway's FAULTS event lcm_not_finite, the firmware never holding."""
    t0 = inj["t_inject"]
    r = {"detected": False, "recovered": False, "latency_periods": None, "problems": []}
    ours = [t for t, m in lcm.between("OBJECT_POSES", t0, t1) if m.source == "fault_sweep"]
    holds = bus.of(FW_FAULT, t0, t1)
    if not ours:
        r["problems"].append("the bad OBJECT_POSES is not in the LCM log")
        return r, holds
    refused = [t for t, m in lcm.between("FAULTS", ours[0], t1)
               if m.source == "gateway" and m.reason_name == "lcm_not_finite"]
    if not refused:
        r["problems"].append("no gateway FAULTS event lcm_not_finite")
    else:
        r["latency_periods"] = math.ceil(round((refused[0] - ours[0]) / period_s, 6))  # log stamps are whole us
        r["on_lcm"] = "FAULTS"
        r["detected"] = r["latency_periods"] <= bound_periods
        if not r["detected"]:
            r["problems"].append(f"refused {r['latency_periods']} periods later, bound {bound_periods}")
    status = lcm.between("PLANNER_STATUS", t0, t1)
    r["recovered"] = not holds and bool(status) and all(m.state_name == "run" for _, m in status)
    if not r["recovered"]:
        r["problems"].append("the firmware left RUN")
    return r, holds


def sweep_table(record, candump, lcmlog, repo, build, rate_hz, silent_periods, heartbeat_ms, pose_timeout_ms):
    """{"injections": [...], "table": {kind: row}, "unexpected_holds": [...], "bounds": ...}."""
    injections = read_record(record)
    bus, lcm = Bus(candump, repo), Lcm(lcmlog, build)
    b = bounds(rate_hz, silent_periods, heartbeat_ms, pose_timeout_ms)
    period_s = 1.0 / rate_hz
    t_first_run = first_run(lcm, 0.0, math.inf)
    unexpected = [(t, s) for t, s in bus.of(FW_FAULT, t_first_run or 0.0, injections[0]["t_inject"])] \
        if injections else []
    out = []
    for i, inj in enumerate(injections):
        t1 = injections[i + 1]["t_inject"] if i + 1 < len(injections) else math.inf
        bound = b[KINDS[inj["kind"]][3]]
        if inj["kind"] == "nonfinite_pose":
            r, extra = judge_refusal(inj, lcm, bus, t1, bound, period_s)
        else:
            r, extra = judge_hold(inj, bus, lcm, t1, bound, pose_timeout_ms * 1000)
        unexpected += extra
        out.append(dict(inj, bound_periods=bound, **r))
    table = {}
    for kind, (what, outcome, start, key, recovery) in KINDS.items():
        mine = [r for r in out if r["kind"] == kind]
        lat = [r["latency_periods"] for r in mine if r["latency_periods"] is not None]
        table[kind] = {"injected": what, "outcome": outcome, "latency_from": start, "recovery": recovery,
                       "injections": len(mine), "detected": sum(r["detected"] for r in mine),
                       "latency_max_periods": max(lat) if lat else None, "bound_periods": b[key],
                       "recovered": sum(r["recovered"] for r in mine)}
    return {"injections": out, "table": table, "bounds": b, "rate_hz": rate_hz, "log_damage": lcm.damage,
            "unexpected_holds": [{"t": round(t, 3), "reason": s["Reason"], "node": s["Node"], "period": s["Detail"]}
                                 for t, s in unexpected]}


def failures(result, min_injections):
    """What makes the sweep fail: too few injections, a kind missing, one not detected or not recovered,
    a hold nobody injected."""
    out = []
    n = len(result["injections"])
    if n < min_injections:
        out.append(f"{n} injections, want at least {min_injections}")
    for kind, row in result["table"].items():
        if row["injections"] == 0:
            out.append(f"{kind}: never injected")
        elif row["detected"] < row["injections"] or row["recovered"] < row["injections"]:
            bad = [f"#{r['index']}: {'; '.join(r['problems'])}" for r in result["injections"]
                   if r["kind"] == kind and r["problems"]]
            out.append(f"{kind}: {row['detected']}/{row['injections']} detected, {row['recovered']} recovered "
                       f"({' | '.join(bad)})")
    for h in result["unexpected_holds"]:
        out.append(f"a hold nobody injected: {h['reason']} node {h['node']} (period {h['period']})")
    return out
