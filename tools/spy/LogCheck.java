// kinsync LCM log checker: decodes every event of the kinsync channels of any LCM log (lcm-logger,
// Python lcm.EventLog) with the generated Java classes, the ones lcm-spy loads, and reports per channel
// the events, decode failures, messages lost (gaps in seq) and seq going backwards. Events on other
// channels are counted, not decoded. Usage: docs/lcm.md, or run it without arguments.
package kinsync.tools;

import java.io.DataInput;
import java.io.EOFException;
import java.io.FileWriter;
import java.io.IOException;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.Map;
import java.util.TreeMap;

public final class LogCheck {
    static final String USAGE = "usage: LogCheck --log FILE [--json OUT] [--require all|CHANNEL,...]\n"
        + "  --log FILE     the LCM log to check\n"
        + "  --json OUT     also write the counts as JSON to OUT\n"
        + "  --require ...  fail when one of these kinsync channels has no event (all: the six)\n"
        + "exit status: 0 no decode failure, loss, reordering or missing channel; 1 otherwise; 2 usage or unreadable log";
    static final String[] CHANNELS = {"OBJECT_POSES", "PLANNER_STATUS", "EE_STATE", "JOINT_STATE", "FAULTS", "COMMAND"};
    static final Class<?>[] TYPES = {kinsync.ks_object_poses_t.class, kinsync.ks_planner_status_t.class,
        kinsync.ks_ee_state_t.class, kinsync.ks_joint_state_t.class, kinsync.ks_fault_t.class, kinsync.ks_command_t.class};

    static final class Stats {
        long events, decoded, failures, lost, backwards, firstUtime, lastUtime;
        long failedSinceSeq; // undecodable events since the last seq: they are not lost
        Long firstSeq, lastSeq;
        String firstFailure;
    }

    public static void main(String[] args) {
        String log = null, json = null, require = "";
        for (int i = 0; i < args.length; i++) {
            String a = args[i], v = i + 1 < args.length ? args[i + 1] : null;
            if (v == null) usage("option " + a + " needs a value");
            if (a.equals("--log")) log = v;
            else if (a.equals("--json")) json = v;
            else if (a.equals("--require")) require = v.equals("all") ? String.join(",", CHANNELS) : v;
            else usage("unknown option " + a);
            i++;
        }
        if (log == null) usage("--log FILE is required");
        List<String> required = new ArrayList<>();
        for (String c : require.split(",")) {
            if (c.isEmpty()) continue;
            if (!Arrays.asList(CHANNELS).contains(c)) usage("--require: " + c + " is not a kinsync channel (" + String.join(", ", CHANNELS) + ")");
            required.add(c);
        }

        Stats[] stats = new Stats[CHANNELS.length];
        for (int i = 0; i < stats.length; i++) stats[i] = new Stats();
        Map<String, Long> other = new TreeMap<>();
        long events = 0;
        try {
            lcm.logging.Log in = new lcm.logging.Log(log, "r");
            while (true) {
                lcm.logging.Log.Event e;
                try { e = in.readNext(); } catch (EOFException end) { break; }
                events++;
                int ch = Arrays.asList(CHANNELS).indexOf(e.channel);
                if (ch < 0) other.merge(e.channel, 1L, Long::sum);
                else account(stats[ch], TYPES[ch], e);
            }
            in.close();
            if (events == 0 && new java.io.File(log).length() > 0) throw new IOException("no LCM event in it");
        } catch (IOException x) {
            System.err.println("LogCheck: cannot read " + log + " as an LCM log: " + x.getMessage());
            System.exit(2);
        }

        boolean ok = true;
        System.out.println("LogCheck: " + log + ": " + events + " events");
        System.out.printf("%-15s %-20s %8s %8s %8s %6s %6s %9s%n", "channel", "type", "events", "decoded", "failures", "lost", "back", "rate_Hz");
        List<String> missing = new ArrayList<>();
        for (int i = 0; i < CHANNELS.length; i++) {
            Stats s = stats[i];
            System.out.printf("%-15s %-20s %8d %8d %8d %6d %6d %9.1f%n", CHANNELS[i], TYPES[i].getSimpleName(),
                s.events, s.decoded, s.failures, s.lost, s.backwards, rate(s));
            if (s.firstFailure != null) System.out.println("  first decode failure: " + s.firstFailure);
            if (s.failures + s.lost + s.backwards > 0) ok = false;
            if (s.events == 0 && required.contains(CHANNELS[i])) { missing.add(CHANNELS[i]); ok = false; }
        }
        for (Map.Entry<String, Long> o : other.entrySet())
            System.out.println("other channel " + o.getKey() + ": " + o.getValue() + " events, not decoded");
        if (!missing.isEmpty()) System.out.println("required channels without events: " + String.join(", ", missing));
        System.out.println("LogCheck: " + (ok ? "ok" : "FAILED"));
        if (json != null) writeJson(json, log, events, ok, stats, other, missing);
        System.exit(ok ? 0 : 1);
    }

    static void account(Stats s, Class<?> type, lcm.logging.Log.Event e) {
        if (s.events++ == 0) s.firstUtime = e.utime;
        s.lastUtime = e.utime;
        lcm.lcm.LCMDataInputStream ins = new lcm.lcm.LCMDataInputStream(e.data);
        long seq;
        try {
            Object m = type.getConstructor(DataInput.class).newInstance(ins);
            if (ins.available() != 0) throw new IOException(ins.available() + " bytes left after decoding");
            seq = type.getField("seq").getInt(m);
        } catch (java.lang.reflect.InvocationTargetException x) {
            fail(s, e, x.getCause().toString(), type);
            return;
        } catch (Exception x) {
            fail(s, e, x.toString(), type);
            return;
        }
        s.decoded++;
        if (s.lastSeq != null) {
            if (seq > s.lastSeq + 1) s.lost += Math.max(0, seq - s.lastSeq - 1 - s.failedSinceSeq);
            else if (seq <= s.lastSeq) s.backwards++;
        } else {
            s.firstSeq = seq;
        }
        s.lastSeq = seq;
        s.failedSinceSeq = 0;
    }

    static void fail(Stats s, lcm.logging.Log.Event e, String why, Class<?> type) {
        s.failures++;
        s.failedSinceSeq++;
        if (s.firstFailure != null) return;
        String fp = "";
        if (e.data.length >= 8) {
            long got = new java.math.BigInteger(1, Arrays.copyOf(e.data, 8)).longValue();
            for (Class<?> t : TYPES)
                try { if (t.getField("LCM_FINGERPRINT").getLong(null) == got && t != type) fp = " (the data is a " + t.getSimpleName() + ")"; }
                catch (ReflectiveOperationException ignored) { }
        }
        s.firstFailure = "event " + e.eventNumber + ", " + e.data.length + " bytes: " + why + fp;
    }

    static double rate(Stats s) {
        return s.events > 1 && s.lastUtime > s.firstUtime ? (s.events - 1) * 1e6 / (s.lastUtime - s.firstUtime) : 0.0;
    }

    static void writeJson(String path, String log, long events, boolean ok, Stats[] stats, Map<String, Long> other, List<String> missing) {
        StringBuilder b = new StringBuilder();
        b.append("{\"log\": ").append(quote(log)).append(", \"events\": ").append(events).append(", \"ok\": ").append(ok);
        b.append(", \"channels\": {");
        for (int i = 0; i < CHANNELS.length; i++) {
            Stats s = stats[i];
            b.append(i == 0 ? "" : ", ").append(quote(CHANNELS[i])).append(": {\"type\": ").append(quote(TYPES[i].getSimpleName()))
                .append(", \"events\": ").append(s.events).append(", \"decoded\": ").append(s.decoded)
                .append(", \"failures\": ").append(s.failures).append(", \"lost\": ").append(s.lost)
                .append(", \"backwards\": ").append(s.backwards).append(", \"first_seq\": ").append(s.firstSeq)
                .append(", \"last_seq\": ").append(s.lastSeq).append(String.format(", \"rate_hz\": %.3f", rate(s)))
                .append(", \"first_failure\": ").append(s.firstFailure == null ? "null" : quote(s.firstFailure)).append("}");
        }
        b.append("}, \"other_channels\": {");
        int n = 0;
        for (Map.Entry<String, Long> o : other.entrySet()) b.append(n++ == 0 ? "" : ", ").append(quote(o.getKey())).append(": ").append(o.getValue());
        b.append("}, \"missing\": [");
        for (int i = 0; i < missing.size(); i++) b.append(i == 0 ? "" : ", ").append(quote(missing.get(i)));
        b.append("]}\n");
        try (FileWriter w = new FileWriter(path)) {
            w.write(b.toString());
        } catch (IOException x) {
            System.err.println("LogCheck: cannot write " + path + ": " + x.getMessage());
            System.exit(2);
        }
    }

    static String quote(String s) {
        StringBuilder b = new StringBuilder("\"");
        for (char c : s.toCharArray()) {
            if (c == '"' || c == '\\') b.append('\\').append(c);
            else if (c < 0x20 || c > 0x7e) b.append(String.format("\\u%04x", (int) c));
            else b.append(c);
        }
        return b.append('"').toString();
    }

    static void usage(String why) {
        System.err.println("LogCheck: " + why + "\n" + USAGE);
        System.exit(2);
    }
}
