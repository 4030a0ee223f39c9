// The lcm-spy check: reads an LCM log of sample messages (tests/lcmtypes/write_log.py) with
// lcm.logging.Log, finds each event's class by its fingerprint the way lcm-spy does (LCMTypeDatabase
// over the class path, i.e. the project's jar), decodes it and compares every field, bit for bit, to
// the message Expected.java builds from the same seed. The Java encoding of the expected message must
// also equal the logged bytes.
//   java -cp lcm.jar:kinsync_lcmtypes.jar:CLASSES DecodeTest LOG [--seed S] [--count N]
// Exit status: 0 when every event matches and every channel has N messages, 1 otherwise, 2 usage.
import java.io.EOFException;
import java.lang.reflect.Array;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;

public final class DecodeTest {
    static final Class<?>[] TYPES = {kinsync.ks_object_poses_t.class, kinsync.ks_planner_status_t.class,
        kinsync.ks_ee_state_t.class, kinsync.ks_joint_state_t.class, kinsync.ks_fault_t.class, kinsync.ks_command_t.class};
    static final List<String> problems = new ArrayList<>();

    public static void main(String[] args) throws Exception {
        String log = null;
        long seed = 20240611;
        int count = 6;
        for (int i = 0; i < args.length; i++) {
            if (args[i].equals("--seed") && i + 1 < args.length) seed = Long.parseLong(args[++i]);
            else if (args[i].equals("--count") && i + 1 < args.length) count = Integer.parseInt(args[++i]);
            else if (log == null && !args[i].startsWith("--")) log = args[i];
            else { System.err.println("usage: DecodeTest LOG [--seed S] [--count N]"); System.exit(2); }
        }
        if (log == null) { System.err.println("usage: DecodeTest LOG [--seed S] [--count N]"); System.exit(2); }

        lcm.spy.LCMTypeDatabase spyTypes = new lcm.spy.LCMTypeDatabase();
        int[] seen = new int[TYPES.length];
        int events = 0;
        lcm.logging.Log in = new lcm.logging.Log(log, "r");
        while (true) {
            lcm.logging.Log.Event e;
            try { e = in.readNext(); } catch (EOFException end) { break; }
            events++;
            int ch = Arrays.asList(Expected.CHANNELS).indexOf(e.channel);
            if (ch < 0) { problems.add("event " + e.eventNumber + ": unknown channel " + e.channel); continue; }
            String what = e.channel + " #" + seen[ch];
            Object expected = Expected.sample(ch, seen[ch]++, seed);
            check(what, e.data, TYPES[ch], expected, spyTypes);
        }
        in.close();
        for (int ch = 0; ch < TYPES.length; ch++)
            if (seen[ch] != count)
                problems.add(Expected.CHANNELS[ch] + ": " + seen[ch] + " messages in the log, expected " + count);
        if (problems.isEmpty()) {
            System.out.println("DecodeTest: " + log + ": " + events + " events, " + count + " on each of the "
                + TYPES.length + " channels, every field as expected");
            return;
        }
        for (String p : problems.subList(0, Math.min(20, problems.size()))) System.out.println("DecodeTest: " + p);
        if (problems.size() > 20) System.out.println("DecodeTest: ... and " + (problems.size() - 20) + " more");
        System.out.println("DecodeTest: FAILED, " + problems.size() + " problems in " + log);
        System.exit(1);
    }

    static void check(String what, byte[] data, Class<?> type, Object expected, lcm.spy.LCMTypeDatabase spyTypes) throws Exception {
        long fp = data.length >= 8 ? new lcm.lcm.LCMDataInputStream(data).readLong() : 0;
        Class<?> found = spyTypes.getClassByFingerprint(fp);
        if (found != type) {
            problems.add(what + ": fingerprint 0x" + Long.toHexString(fp) + " is "
                + (found == null ? "unknown to lcm-spy's class path" : found.getName()) + ", expected " + type.getName());
            return;
        }
        lcm.lcm.LCMDataInputStream ins = new lcm.lcm.LCMDataInputStream(data);
        Object got;
        try {
            got = type.getConstructor(java.io.DataInput.class).newInstance(ins);
        } catch (java.lang.reflect.InvocationTargetException x) {
            problems.add(what + ": decode failed: " + x.getCause());
            return;
        }
        if (ins.available() != 0) problems.add(what + ": " + ins.available() + " bytes left after decoding");
        compare(what + " ", got, expected);
        lcm.lcm.LCMDataOutputStream out = new lcm.lcm.LCMDataOutputStream();
        ((lcm.lcm.LCMEncodable) expected).encode(out);
        if (!Arrays.equals(out.toByteArray(), data)) problems.add(what + ": Java encoding of the expected message differs from the log's bytes");
    }

    /** Field by field; floating point by bits. */
    static void compare(String path, Object got, Object want) throws IllegalAccessException {
        if (got == null || want == null) {
            if (got != want) problems.add(path + ": got " + got + ", expected " + want);
        } else if (want.getClass().isArray()) {
            int n = Array.getLength(want);
            if (Array.getLength(got) != n) { problems.add(path + ": length " + Array.getLength(got) + ", expected " + n); return; }
            for (int i = 0; i < n; i++) compare(path + "[" + i + "]", Array.get(got, i), Array.get(want, i));
        } else if (want instanceof Double) {
            if (Double.doubleToRawLongBits((Double) got) != Double.doubleToRawLongBits((Double) want))
                problems.add(path + ": got " + got + ", expected " + want);
        } else if (want instanceof Float) {
            if (Float.floatToRawIntBits((Float) got) != Float.floatToRawIntBits((Float) want))
                problems.add(path + ": got " + got + ", expected " + want);
        } else if (want instanceof Number || want instanceof Boolean || want instanceof String) {
            if (!want.equals(got)) problems.add(path + ": got " + got + ", expected " + want);
        } else {
            for (Field f : want.getClass().getDeclaredFields())
                if (!Modifier.isStatic(f.getModifiers()))
                    compare(path + (path.endsWith(" ") ? "" : ".") + f.getName(), f.get(got), f.get(want));
        }
    }
}
