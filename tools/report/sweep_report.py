"""The fault sweep's table (sweep_table.py) for people: markdown for docs/firmware.md and the judge's log,
an HTML section for the rig report (rig_report.py --sweep)."""
import json

from lcm_log import LogError


def markdown(result):
    """The table as docs/firmware.md has it."""
    lines = ["| fault | injected as | expected | injections | detected | latency max (bound), periods | recovered |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for kind, r in result["table"].items():
        lat = "—" if r["latency_max_periods"] is None else r["latency_max_periods"]
        lines.append(f"| {kind} | {r['injected']} | {r['outcome']} | {r['injections']} | {r['detected']} | "
                     f"{lat} ({r['bound_periods']}) | {r['recovered']} |")
    return "\n".join(lines)


def report_section(path):
    """(table, HTML section) of a sweep result file (sweep_judge.py --json), for tools/report/rig_report.py."""
    try:
        with open(path) as f:
            result = json.load(f)
        return result["table"], html(result)
    except (OSError, ValueError, KeyError) as e:
        raise LogError(f"{path}: not a fault sweep result ({e})")


def html(result):
    """The table as a section of the rig report."""
    rows = "".join(f"<tr><td>{k}<td>{r['injected']}<td>{r['outcome']}<td>{r['injections']}<td>{r['detected']}"
                   f"<td>{'—' if r['latency_max_periods'] is None else r['latency_max_periods']}"
                   f"<td>{r['bound_periods']}<td>{r['recovered']}<td>{r['recovery']}</tr>\n"
                   for k, r in result["table"].items())
    unexpected = "".join(f"<li>{h['reason']} node {h['node']} (period {h['period']}, candump time {h['t']} s)</li>"
                         for h in result["unexpected_holds"]) or "<li>none</li>"
    return ("<h2>Fault sweep</h2><p>Latency in control periods at "
            f"{result['rate_hz']} Hz, from the fault's first trace on the bus to the firmware's hold "
            "(the gateway's refusal: from the bad message).</p><table><tr><th>fault<th>injected as<th>expected"
            "<th>injections<th>detected<th>latency max<th>bound<th>recovered<th>recovery</tr>\n"
            f"{rows}</table>\n<p>Holds nobody injected:</p><ul>{unexpected}</ul>\n")
