// The sample kinsync messages the decode test expects, built in Java from the seed with the rules of
// tools/spy/ks_samples.py (its docstring), independently of the Python that wrote the log. Keep the
// two in step: same draws, same order, same ranges.
import kinsync.*;

final class Expected {
    static final String[] CHANNELS = {"OBJECT_POSES", "PLANNER_STATUS", "EE_STATE", "JOINT_STATE", "FAULTS", "COMMAND"};
    static final long T0 = 1_700_000_000_000_000L;
    static final String[] STATES = {"boot", "configure", "enable", "ready", "run", "hold", "fault"};
    static final String[] REASONS = {"none", "drive_silent", "heartbeat_lost", "drive_fault", "emcy", "target_stale", "target_invalid", "planner_error", "config_failed", "command", "task_missing"}; // docs/firmware.md
    static final String[] SOURCES = {"taskgen", "vision"};
    static final String[] FAULT_SOURCES = {"firmware", "drive", "gateway"};
    static final int[] DRIVE_WORDS = {0x0627, 0x0623, 0x0621, 0x0660, 0x0608};
    static final String[] DRIVE_NAMES = {"operation_enabled", "switched_on", "ready_to_switch_on", "switch_on_disabled", "fault"};

    // splitmix64, one stream per message
    private long s;
    private Expected(long seed, int ch, int k) { s = seed ^ ((long) ch << 32) ^ k; }
    private long next() {
        s += 0x9E3779B97F4A7C15L;
        long z = s;
        z = (z ^ (z >>> 30)) * 0xBF58476D1CE4E5B9L;
        z = (z ^ (z >>> 27)) * 0x94D049BB133111EBL;
        return z ^ (z >>> 31);
    }
    private double u() { return (next() >>> 11) * 0x1.0p-53; }
    private double real(double lo, double hi) { return lo + (hi - lo) * u(); }
    private float f32(double lo, double hi) { return (float) real(lo, hi); }
    private int below(int n) { return (int) ((next() >>> 1) % n); }
    private boolean flag() { return (next() & 1) == 1; }
    private double[] reals(int n, double lo, double hi) {
        double[] v = new double[n];
        for (int i = 0; i < n; i++) v[i] = real(lo, hi);
        return v;
    }
    private double[][] vecs(int n, int width, double lo, double hi) {
        double[][] v = new double[n][];
        for (int i = 0; i < n; i++) v[i] = reals(width, lo, hi);
        return v;
    }

    /** Message k of channel index ch: one of the generated kinsync classes. */
    static Object sample(int ch, int k, long seed) {
        Expected r = new Expected(seed, ch, k);
        long utime = T0 + 33333L * k + ch;
        int seq = 1000 * (ch + 1) + k;
        switch (ch) {
        case 0: { ks_object_poses_t m = new ks_object_poses_t();
            m.utime = utime; m.seq = seq;
            m.source = SOURCES[r.below(2)];
            m.n_frames = (short) (k % 4);
            m.frames = new ks_object_frame_t[m.n_frames];
            for (int i = 0; i < m.n_frames; i++) {
                ks_object_frame_t f = new ks_object_frame_t();
                f.id = r.below(8);
                f.stamp_us = T0 + r.below(1_000_000);
                f.position = r.reals(3, -1.0, 1.0);
                double[] q = r.reals(4, -1.0, 1.0);
                double n = Math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
                f.orientation = new double[] {q[0] / n, q[1] / n, q[2] / n, q[3] / n};
                f.quality = r.f32(0.0, 1.0);
                m.frames[i] = f;
            }
            return m; }
        case 1: { ks_planner_status_t m = new ks_planner_status_t();
            m.utime = utime; m.seq = seq;
            m.fw_time_us = r.next();
            m.state = (byte) r.below(7);
            m.state_name = STATES[m.state];
            m.reason = (byte) r.below(REASONS.length);
            m.reason_name = REASONS[m.reason];
            m.fault_node = (byte) r.below(14);
            m.method_subbase = r.flag(); m.network = r.flag(); m.task_ready = r.flag();
            int n = 1 + k % 3;
            m.n_ees = (short) n;
            m.err_norm = new float[n]; for (int i = 0; i < n; i++) m.err_norm[i] = r.f32(0.0, 0.1);
            m.gain = new float[n]; for (int i = 0; i < n; i++) m.gain[i] = r.f32(1.0, 3.0);
            m.winner = new boolean[n]; for (int i = 0; i < n; i++) m.winner[i] = r.flag();
            m.loop_time_us = r.below(2000);
            m.overruns = r.below(10); m.fw_rx_dropped = r.below(100); m.fw_poses_dropped = r.below(100);
            m.gw_can_rx = r.below(1_000_000_000); m.gw_can_rejects = r.below(1000);
            m.gw_lcm_rejects = r.below(1000); m.gw_poses_sent = r.below(1_000_000);
            return m; }
        case 2: { ks_ee_state_t m = new ks_ee_state_t();
            m.utime = utime; m.seq = seq;
            int n = 1 + k % 3;
            m.n_ees = (short) n;
            m.position = r.vecs(n, 3, -1.0, 1.0);
            m.rotvec = r.vecs(n, 3, -3.0, 3.0);
            m.target_position = r.vecs(n, 3, -1.0, 1.0);
            m.target_rotvec = r.vecs(n, 3, -3.0, 3.0);
            m.pos_error = r.reals(n, 0.0, 0.01);
            m.rot_error = r.reals(n, 0.0, 0.05);
            m.velocity = r.vecs(n, 6, -0.5, 0.5);
            m.target_velocity = r.vecs(n, 6, -0.5, 0.5);
            return m; }
        case 3: { ks_joint_state_t m = new ks_joint_state_t();
            m.utime = utime; m.seq = seq;
            int n = 13 + k % 3;
            m.n_joints = (short) n;
            m.position = r.reals(n, -3.1, 3.1);
            m.velocity = r.reals(n, -1.0, 1.0);
            m.command = r.reals(n, -3.1, 3.1);
            m.statusword = new int[n];
            m.drive_state = new String[n];
            for (int i = 0; i < n; i++) {
                int d = r.below(DRIVE_WORDS.length);
                m.statusword[i] = DRIVE_WORDS[d];
                m.drive_state[i] = DRIVE_NAMES[d];
            }
            return m; }
        case 4: { ks_fault_t m = new ks_fault_t();
            m.utime = utime; m.seq = seq;
            m.source = FAULT_SOURCES[r.below(3)];
            m.reason = (byte) r.below(REASONS.length);
            m.reason_name = REASONS[m.reason];
            m.node = (byte) r.below(14);
            m.emcy_code = (int) r.next();
            m.detail = r.next();
            m.text = m.source + " " + m.reason_name + " node " + m.node + " (sample " + k + ")";
            return m; }
        case 5: { ks_command_t m = new ks_command_t();
            m.utime = utime; m.seq = seq;
            m.command = (byte) (1 + r.below(6));
            m.method = (byte) r.below(2);
            m.network = r.flag();
            m.param = (byte) (1 + r.below(4));
            m.value = r.f32(-10.0, 10.0);
            return m; }
        default: throw new IllegalArgumentException("no channel index " + ch);
        }
    }
}
