#!/usr/bin/python3
"""make bench, on the target: runs kinsync-stm32f405-bench in qemu-system-arm (netduinoplus2) with
-icount shift=0 and prints, for dual_arm_13's four planner settings, the instructions of one period
and an estimate of its cycles and time at 168 MHz; the stack and flash the image uses; the headroom
at 100 Hz and 1 kHz.

Two independent counts of the same instructions: the image's own SysTick around each step (with
-icount shift=0 one instruction is 1 ns of virtual time, and SysTick counts 168 of every 1000), and
QEMU's trace of every translation block executed between ks_bench_begin and ks_bench_end (-d
in_asm,exec,nochain), which also gives the instruction mix. Cycles are the mix weighted with the
Cortex-M4 costs below (ARM DDI 0439 table 3-1 and the FPU's table 7-1): an estimate, not a
measurement; flash wait states are taken as hidden by the ART accelerator (prefetch and caches on).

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

INSN = re.compile(r"^0x([0-9a-f]+):\s+((?:[0-9a-f]{4} ?)+)\s+(\S+)\s*(.*)$")
TRACE = re.compile(r"^Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/")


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
    """per measured step: (instructions, cycles, mix) from the executed blocks between the markers"""
    out, inside, pending = [], False, None
    counts, cycles, mix = 0, 0, {}

    def close_branch(next_pc):
        nonlocal cycles
        if pending is not None:
            pc, size, m = pending
            cycles += 3 if next_pc != pc + size else 1
    for line in log:
        t = TRACE.match(line)
        if not t:
            continue
        pc = int(t.group(1), 16)
        if pc == begin:
            inside, counts, cycles, mix, pending = True, 0, 0, {}, None
            continue
        if pc == end and inside:
            close_branch(pc)
            out.append((counts, cycles, mix))
            inside = False
            continue
        if not inside:
            continue
        close_branch(pc)
        pending = None
        for ipc, size, m, ops in tbs[pc]:
            counts += 1
            mix[m] = mix.get(m, 0) + 1
            if m in BRANCHES:
                pending = (ipc, size, m)
            elif m in MULTI:
                cycles += multi_cost(m, ops)
            else:
                cycles += COST.get(m, 1)
    return out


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
    runs = [l for l in bench if l.startswith("bench ") and " steps " in l]
    if len(runs) != 4:
        sys.exit("image_bench: the image did not report four runs:\n  " + "\n  ".join(bench))
    with open(trace) as f:
        log = f.read().splitlines()
    tbs = parse_tbs(log)
    steps = windows(log, tbs, begin, end)
    if not a.keep_trace:
        os.remove(trace)
    per_run = len(steps) // 4
    print(f"kinsync bench on the target: dual_arm_13, one planner period executed by "
          f"{os.path.basename(a.elf)} in qemu-system-arm (netduinoplus2, -icount shift=0), {per_run} periods each")
    print(f"{'method':<12} {'network':<8} {'instructions':>12} {'(SysTick)':>10} {'est. cycles':>12} {'est. us at 168 MHz':>19}"
          f" {'of 10 ms':>9} {'of 1 ms':>8}")
    total_mix, mismatch = {}, False
    for r, line in enumerate(runs):
        f = line.split()
        method, network, median_counts = f[1], f[3], int(f[f.index("median") + 1])
        mine = steps[r * per_run:(r + 1) * per_run]
        insns = statistics.median(s[0] for s in mine)
        cyc = statistics.median(s[1] for s in mine)
        for s in mine:
            for k, v in s[2].items():
                total_mix[k] = total_mix.get(k, 0) + v
        if abs(insns - median_counts * NS_PER_COUNT) > 0.01 * insns + 10:
            print(f"image_bench: the trace ({insns:.0f}) and SysTick ({median_counts * NS_PER_COUNT:.0f}) "
                  f"disagree for {method} network {network}", file=sys.stderr)
            mismatch = True
        us = cyc / CPU_HZ * 1e6
        print(f"{method:<12} {network:<8} {insns:>12.0f} {median_counts * NS_PER_COUNT:>10.0f} {cyc:>12.0f} {us:>19.0f}"
              f" {us / 1e4 * 100:>8.1f}% {us / 1e3 * 100:>7.1f}%")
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
    return 1 if mismatch else 0


if __name__ == "__main__":
    sys.exit(main())
