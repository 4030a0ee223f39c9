#!/usr/bin/python3
"""make bench, on the target: runs kinsync-stm32f405-bench in qemu-system-arm (netduinoplus2) with
-icount shift=0 and prints, for dual_arm_13's four planner settings of the paper and kinsync's sync
method, the instructions of one period and an estimate of its cycles and time at 168 MHz (and the
sync method's against the traditional one's); the stack and flash the image uses; the headroom
at 100 Hz and 1 kHz; then, for the paper's settings, the period per part: FK, Jacobians, DLS solve and
limits, each re-run by the image on its own on the period's own inputs (target/bench_parts.c), and the
rest of the period.

Two independent counts of the same instructions: the image's own SysTick around each step (with
-icount shift=0 one instruction is 1 ns of virtual time, and SysTick counts 168 of every 1000), and
QEMU's trace of every translation block executed between ks_bench_begin and ks_bench_end (-d
in_asm,exec,nochain), which also gives the instruction mix. Cycles are the mix weighted with the
Cortex-M4 costs below (ARM DDI 0439 table 3-1 and the FPU's table 7-1): an estimate, not a
measurement; flash wait states are taken as hidden by the ART accelerator (prefetch and caches on).
Each part and the period must be counted alike by both (1 % + 10 instructions), and the parts' medians
must sum to the period's within 3 %, or the script fails.

usage: image_bench.py ELF [--keep-trace FILE]"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile

NS_PER_COUNT = 1e9 / 168e6  # SysTick at 168 MHz of QEMU's icount time (1 instruction = 1 ns)
CPU_HZ = 168e6

# cycles per instruction, by mnemonic (condition and width suffixes stripped); branches: taken 1 + 2
# (pipeline refill), not taken 1; loads 2 (a load right after a load pipelines to 1: not modelled),
# stores 1 (write buffer); multiple loads/stores 1 + registers (+ 2 with pc)
COST = {}


def costs(cycles, mnemonics):
    for m in mnemonics.split():
        COST[m] = cycles


costs(1, "add adds addw subw adc adcs sub subs sbc sbcs rsb rsbs mov movs movw movt mvn mvns cmp cmn tst teq and ands "
         "orr orrs orn eor eors bic bics lsl lsls lsr lsrs asr asrs ror rors rrx uxtb uxth sxtb sxth ubfx sbfx "
         "bfi bfc clz rev mul muls umull smull umlal smlal uadd8 usub8 sel nop adr it ite itt itte ittt itee "
         "ittee iteee itet ittet itete itett ittte isb dsb dmb cpsid cpsie wfi")
costs(2, "mla mls")
costs(7, "udiv sdiv")  # 2 to 12, by the operands: the middle
costs(2, "ldr ldrb ldrh ldrsb ldrsh ldrex")
costs(1, "str strb strh strex")
costs(3, "ldrd strd")
costs(1, "vadd vsub vmul vnmul vneg vabs vcmp vcmpe vmov vcvt vmrs vmsr vsel vmaxnm vminnm")
costs(3, "vmla vmls vnmla vnmls vfma vfms vfnma vfnms")
costs(14, "vdiv vsqrt")
costs(2, "vldr vstr")
BRANCHES = {"b", "bl", "blx", "bx", "cbz", "cbnz", "tbb", "tbh"}
MULTI = {"push", "pop", "ldm", "ldmia", "ldmdb", "stm", "stmia", "stmdb", "vpush", "vpop", "vldmia", "vstmia",
         "vldmdb", "vstmdb", "vldm", "vstm"}
CONDITIONS = ("eq", "ne", "cs", "hs", "cc", "lo", "mi", "pl", "vs", "vc", "hi", "ls", "ge", "lt", "gt", "le", "al")

PARTS = ["fk", "jacobians", "dls", "limits"]  # timed after each period, in this order (target/bench.h)
PART_NAMES = {"fk": "FK", "jacobians": "Jacobians", "dls": "DLS solve", "limits": "limits", "rest": "rest"}
SUM_TOLERANCE = 0.03  # the parts' medians sum to the period's median within 3 %, or the bench fails
LINE = re.compile(r"^bench (\S+) network (\S+)(?: part (\S+))? steps (\d+) systick min -?\d+ median (-?\d+) max -?\d+$")
INSN = re.compile(r"^0x([0-9a-f]+):\s+((?:[0-9a-f]{4} ?)+)\s+(\S+)\s*(.*)$")
TRACE = re.compile(r"^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/[0-9a-f]+/([0-9a-f]+)\]")
REWOUND = re.compile(r"^cpu_io_recompile: rewound execution of TB to ([0-9a-f]+)")
STOPPED = "Stopped execution of TB chain before"
CF_COUNT_MASK = 0x1FF  # the block's instruction limit in its cflags (QEMU 7.2), 0: none


def base(mnemonic):
    """ldr.w -> ldr; addeq -> add; vmul.f32 -> vmul; blt -> b"""
    m = mnemonic.split(".")[0].lower()
    if m in COST or m in BRANCHES or m in MULTI:
        return m
    for c in CONDITIONS:
        if m.endswith(c) and (m[:-2] in COST or m[:-2] in BRANCHES or m[:-2] in MULTI):
            return m[:-2]
    return m


def multi_cost(m, operands):
    regs = operands.count(",") + 1 if "{" in operands else 1
    if "-" in operands:  # a range like {d8-d15} or {r4-r7}
        a, b = re.findall(r"[rsd](\d+)\s*-\s*[rsd](\d+)", operands)[0]
        regs += int(b) - int(a)
    return 1 + regs + (2 if "pc" in operands and m.startswith(("pop", "ldm")) else 0)


def parse_tbs(log):
    """translation blocks: start pc -> [(pc, size, mnemonic, operands)], from the in_asm blocks"""
    tbs, cur = {}, None
    for line in log:
        if line.startswith("IN:"):
            cur = []
            continue
        m = INSN.match(line)
        if m and cur is not None:
            if not cur:
                tbs[int(m.group(1), 16)] = cur
            cur.append((int(m.group(1), 16), len(m.group(2).split()) * 2, base(m.group(3)), m.group(4)))
        elif not line.strip():
            cur = None
    return tbs


def windows(log, tbs, begin, end):
    """per measured step: (instructions, cycles, mix) from the executed blocks between the markers, each
    counted when the next block shows where it ended. -icount cuts a block short at an I/O access that is
    not its last instruction (the SysTick reads: "rewound execution of TB to" the access, run again as a
    block of its own) and leaves one unexecuted when its instruction budget ran out ("Stopped execution")."""
    out, inside, held = [], False, None
    counts, cycles, mix = 0, 0, {}

    def count(block, next_pc):
        nonlocal counts, cycles
        for k, (pc, size, m, ops) in enumerate(block):
            counts += 1
            mix[m] = mix.get(m, 0) + 1
            if m in BRANCHES:
                cycles += 3 if k == len(block) - 1 and next_pc != pc + size else 1
            elif m in MULTI:
                cycles += multi_cost(m, ops)
            else:
                cycles += COST.get(m, 1)
    for line in log:
        t = TRACE.match(line)
        if not t:
            r = REWOUND.match(line)
            if inside and held and r:
                held = [i for i in held if i[0] < int(r.group(1), 16)]
            elif inside and line.startswith(STOPPED):
                held = []
            continue
        pc = int(t.group(1), 16)
        if pc == begin:
            inside, counts, cycles, mix, held = True, 0, 0, {}, None
            continue
        if not inside:
            continue
        if held is not None:
            count(held, pc)
        if pc == end:
            out.append((counts, cycles, mix))
            inside = False
            continue
        held = tbs[pc][:int(t.group(2), 16) & CF_COUNT_MASK or None]  # a block of the first n only
    return out


def disagree(what, insns, systick):
    """the trace's and SysTick's counts of the same code differ by more than 1 % + 10 instructions"""
    if abs(insns - systick * NS_PER_COUNT) <= 0.01 * insns + 10:
        return False
    print(f"image_bench: the trace ({insns:.0f}) and SysTick ({systick * NS_PER_COUNT:.0f}) disagree for {what}",
          file=sys.stderr)
    return True


def print_parts(rows):
    """the table of the parts; True when a run's parts do not sum to its period within SUM_TOLERANCE"""
    print("per part of the period (each timed on its own on the period's inputs, medians; the rest is the period "
          "less the four parts, period by period: errors, rotation logs, network, building the systems, bookkeeping)")
    print(f"{'method':<12} {'network':<8} {'part':<10} {'instructions':>12} {'(SysTick)':>10} {'est. cycles':>12}"
          f" {'of the period':>14}")
    bad = False
    for method, network in dict.fromkeys((r[0], r[1]) for r in rows):
        mine = [r for r in rows if r[:2] == (method, network)]
        for _, _, part, insns, systick, cyc, period in mine:
            print(f"{method:<12} {network:<8} {PART_NAMES[part]:<10} {insns:>12.0f} {systick:>10.0f} {cyc:>12.0f}"
                  f" {100 * insns / period:>13.1f}%")
        total, period = sum(r[3] for r in mine), mine[0][6]
        print(f"{method:<12} {network:<8} {'sum':<10} {total:>12.0f} {'':>10} {'':>12} {100 * total / period:>13.1f}%"
              f"  (the period: {period:.0f})")
        if abs(total - period) > SUM_TOLERANCE * period:
            print(f"image_bench: {method} network {network}: the parts sum to {total:.0f}, not within "
                  f"{100 * SUM_TOLERANCE:.0f} % of the period's {period:.0f}", file=sys.stderr)
            bad = True
    return bad


def symbol(elf, name):
    nm = subprocess.run(["arm-none-eabi-nm", elf], capture_output=True, text=True, check=True).stdout
    for line in nm.splitlines():
        f = line.split()
        if len(f) == 3 and f[2] == name:
            return int(f[0], 16) & ~1
    sys.exit(f"image_bench: no symbol {name} in {elf}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("elf")
    ap.add_argument("--keep-trace")
    a = ap.parse_args()
    begin, end = symbol(a.elf, "ks_bench_begin"), symbol(a.elf, "ks_bench_end")
    trace = a.keep_trace or tempfile.mktemp(prefix="kinsync-bench-", suffix=".log")
    q = subprocess.Popen(["qemu-system-arm", "-M", "netduinoplus2", "-icount", "shift=0", "-display", "none",
                          "-monitor", "none", "-serial", "stdio", "-d", "in_asm,exec,nochain", "-D", trace,
                          "-kernel", a.elf], stdout=subprocess.PIPE, stdin=subprocess.DEVNULL)
    lines, buf = [], b""  # bytes: a text pipe would hold a last CR back, waiting for an LF
    while True:
        ch = q.stdout.read(1)
        if not ch:
            break
        if ch in b"\r\n":
            if buf:
                lines.append(buf.decode("ascii", "replace"))
                if buf == b"bench done":
                    break
            buf = b""
        else:
            buf += ch
    q.kill()
    q.wait()
    bench = [l.split(": ", 1)[-1] for l in lines if "bench " in l]
    counts = {}  # (method, network) -> {"period" or a part: SysTick median}, in the image's order
    for l in bench:
        m = LINE.match(l)
        if m:
            counts.setdefault((m[1], m[2]), {})[m[3] or "period"] = int(m[5])
    runs = list(counts)
    if len(runs) != 5 or any(list(counts[r]) != ["period"] + PARTS + ["rest"] for r in runs[:4]) \
            or list(counts[runs[4]]) != ["period"] or runs[4][0] != "sync":
        sys.exit("image_bench: the image did not report the paper's four runs with their parts and the sync method's "
                 "period:\n  " + "\n  ".join(bench))
    steps_per_run = int(LINE.match(next(l for l in bench if LINE.match(l)))[4])
    with open(trace) as f:
        log = f.read().splitlines()
    tbs = parse_tbs(log)
    steps = windows(log, tbs, begin, end)
    if not a.keep_trace:
        os.remove(trace)
    per_step = 1 + len(PARTS)  # the period's bracket, then each part's (target/bench.h); the sync method's: 1
    if len(steps) != (4 * per_step + 1) * steps_per_run:
        sys.exit(f"image_bench: {len(steps)} brackets in the trace, not 4 runs x {steps_per_run} periods x {per_step}"
                 f" + {steps_per_run} sync periods")
    print(f"kinsync bench on the target: dual_arm_13, one planner period executed by "
          f"{os.path.basename(a.elf)} in qemu-system-arm (netduinoplus2, -icount shift=0), {steps_per_run} periods each")
    print(f"{'method':<12} {'network':<8} {'instructions':>12} {'(SysTick)':>10} {'est. cycles':>12} {'est. us at 168 MHz':>19}"
          f" {'of 10 ms':>9} {'of 1 ms':>8}")
    total_mix, mismatch, rows = {}, False, []
    first = {}  # the median instructions of each run's period
    for r, ((method, network), c) in enumerate(counts.items()):
        with_parts = r < 4
        mine = steps[r * steps_per_run * per_step:(r + 1) * steps_per_run * per_step] if with_parts else \
            steps[4 * steps_per_run * per_step:]
        period = mine[0::per_step] if with_parts else mine
        parts = {p: mine[1 + i::per_step] for i, p in enumerate(PARTS)} if with_parts else {}
        if with_parts:
            parts["rest"] = [tuple(s[k] - sum(parts[p][i][k] for p in PARTS) for k in (0, 1))
                             for i, s in enumerate(period)]
        insns = statistics.median(s[0] for s in period)
        cyc = statistics.median(s[1] for s in period)
        for s in period:
            for k, v in s[2].items():
                total_mix[k] = total_mix.get(k, 0) + v
        mismatch |= disagree(f"{method} network {network}", insns, c["period"])
        us = cyc / CPU_HZ * 1e6
        print(f"{method:<12} {network:<8} {insns:>12.0f} {c['period'] * NS_PER_COUNT:>10.0f} {cyc:>12.0f} {us:>19.0f}"
              f" {us / 1e4 * 100:>8.1f}% {us / 1e3 * 100:>7.1f}%")
        first[(method, network)] = (insns, cyc)
        if not with_parts:
            continue
        for p, w in parts.items():
            part = statistics.median(s[0] for s in w)
            if p != "rest":  # the rest is the period less the parts: its two counts differ by no more than theirs
                mismatch |= disagree(f"{method} network {network} {p}", part, c[p])
            rows.append((method, network, p, part, c[p] * NS_PER_COUNT, statistics.median(s[1] for s in w), insns))
    sync, trad = first[("sync", "off")], first[("traditional", "off")]
    print(f"sync / traditional (network off): {sync[0] / trad[0]:.2f} in instructions, {sync[1] / trad[1]:.2f} in "
          f"estimated cycles")
    n = sum(total_mix.values())
    top = sorted(total_mix.items(), key=lambda kv: -kv[1])[:12]
    print("instruction mix (all runs): " + ", ".join(f"{k} {100 * v / n:.1f}%" for k, v in top))
    unknown = {k: v for k, v in total_mix.items() if k not in COST and k not in BRANCHES and k not in MULTI}
    print(f"no listed cost, counted as 1 cycle: {100 * sum(unknown.values()) / n:.2f}% of the instructions"
          + (f" ({', '.join(sorted(unknown))})" if unknown else ""))
    stack = [l for l in bench if l.startswith("bench stack")]
    print("stack: " + (stack[0][len("bench stack "):] if stack else "not reported") + " (high-water mark during the bench)")
    size = subprocess.run(["arm-none-eabi-size", a.elf], capture_output=True, text=True).stdout.splitlines()[-1].split()
    print(f"bench image: flash {int(size[0]) + int(size[1])} bytes of 1048576, SRAM data + bss "
          f"{int(size[1]) + int(size[2])} bytes of 131072 (the product images: make firmware)")
    return 1 if print_parts(rows) or mismatch else 0


if __name__ == "__main__":
    sys.exit(main())
