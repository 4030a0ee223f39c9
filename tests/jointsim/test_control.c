/* The run-time actions of kinsync-jointsim (tools/jointsim/control.c): every action of --help parsed into
 * what it says, comments and blanks, malformed lines rejected with a message that names what is wrong, the
 * --inject T:ACTION form, the canonical text, applying an action to one drive or all, the status line. */
#include "fixture.h"

#include <stdio.h>

#include "control.h"

static int parse(const char *line, ks_action *a, char *err, size_t len) { return ks_action_parse(line, a, err, len); }

static ks_action parsed(const char *line)
{
    ks_action a;
    char err[200] = "";
    int r = parse(line, &a, err, sizeof err);
    if (r != 1) fail_msg("'%s': returned %d (%s)", line, r, err);
    return a;
}

static void each_action_of_the_help(void **state)
{
    (void)state;
    ks_action a = parsed("silence 3");
    assert_int_equal(a.kind, KS_ACT_SILENCE);
    assert_int_equal(a.node, 3);
    a = parsed("restore 1");
    assert_int_equal(a.kind, KS_ACT_RESTORE);
    assert_int_equal(a.node, 1);
    a = parsed("noheartbeat 6");
    assert_int_equal(a.kind, KS_ACT_NOHEARTBEAT);
    assert_int_equal(a.node, 6);
    a = parsed("stick 24"); /* KS_BUS_MAX_NODE */
    assert_int_equal(a.kind, KS_ACT_STICK);
    assert_int_equal(a.node, 24);
    a = parsed("emcy 2 0x2310");
    assert_int_equal(a.kind, KS_ACT_EMCY);
    assert_int_equal(a.node, 2);
    assert_int_equal(a.code, 0x2310);
    assert_int_equal(a.fault, 0);
    a = parsed("emcy 2 0x2310 fault");
    assert_int_equal(a.kind, KS_ACT_EMCY);
    assert_int_equal(a.code, 0x2310);
    assert_int_equal(a.fault, 1);
    a = parsed("emcy 7 8976"); /* decimal: 0x2310 */
    assert_int_equal(a.node, 7);
    assert_int_equal(a.code, 0x2310);
    a = parsed("emcy 1 0xffff");
    assert_int_equal(a.code, 0xFFFF);
    a = parsed("emcy 1 0");
    assert_int_equal(a.code, 0);
    a = parsed("fault 5");
    assert_int_equal(a.kind, KS_ACT_FAULT);
    assert_int_equal(a.node, 5);
    a = parsed("drop 0.25");
    assert_int_equal(a.kind, KS_ACT_DROP);
    assert_int_equal(a.node, 0); /* every drive */
    assert_true(a.fraction == 0.25);
    a = parsed("drop 4 1");
    assert_int_equal(a.kind, KS_ACT_DROP);
    assert_int_equal(a.node, 4);
    assert_true(a.fraction == 1.0);
    a = parsed("drop 0");
    assert_true(a.fraction == 0.0);
    a = parsed("drop all 0.5");
    assert_int_equal(a.node, 0);
    assert_true(a.fraction == 0.5);
    a = parsed("status");
    assert_int_equal(a.kind, KS_ACT_STATUS);
    a = parsed("quit");
    assert_int_equal(a.kind, KS_ACT_QUIT);
    /* NODE may be "all" */
    const char *all[] = {"silence all", "restore all", "noheartbeat all", "stick all", "emcy all 0x1000",
                         "fault all"};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) assert_int_equal(parsed(all[i]).node, 0);
}

static void spacing_comments_and_blanks(void **state)
{
    (void)state;
    ks_action a = parsed("  \tsilence\t 3   ");
    assert_int_equal(a.kind, KS_ACT_SILENCE);
    assert_int_equal(a.node, 3);
    a = parsed("emcy 2 0x2310 fault # over-current on node 2");
    assert_int_equal(a.fault, 1);
    a = parsed("drop 0.5#no space before the comment");
    assert_true(a.fraction == 0.5);
    a = parsed("quit\r"); /* a CRLF line end */
    assert_int_equal(a.kind, KS_ACT_QUIT);
    const char *blank[] = {"", "   ", "\t", "# a comment", "   # indented comment silence 3"};
    for (size_t i = 0; i < sizeof blank / sizeof blank[0]; i++) {
        char err[64] = "untouched";
        assert_int_equal(parse(blank[i], &a, err, sizeof err), 0);
        assert_string_equal(err, "untouched");
    }
}

/* line -> the words its message must hold */
static void rejected(const char *line, const char *want1, const char *want2)
{
    ks_action a;
    char err[200] = "";
    int r = parse(line, &a, err, sizeof err);
    if (r != -1) fail_msg("'%s' accepted (%d)", line, r);
    if (strstr(err, want1) == NULL || (want2 != NULL && strstr(err, want2) == NULL))
        fail_msg("'%s': message '%s' does not say '%s'%s%s", line, err, want1, want2 ? " and " : "", want2 ? want2 : "");
}

static void malformed_lines_rejected(void **state)
{
    (void)state;
    /* node out of range */
    rejected("silence 0", "node '0'", "1..24 or all");
    rejected("silence 25", "node '25'", "1..24 or all");
    rejected("stick -1", "node '-1'", "1..24");
    rejected("restore 3x", "node '3x'", NULL);
    rejected("fault three", "node 'three'", NULL);
    rejected("emcy 99 0x1000", "node '99'", NULL);
    rejected("drop 30 0.5", "node '30'", NULL);
    rejected("silence 4294967299", "node '4294967299'", NULL);
    /* bad fraction */
    rejected("drop 1.5", "drop fraction '1.5'", "0..1");
    rejected("drop -0.1", "drop fraction '-0.1'", "0..1");
    rejected("drop nan", "drop fraction 'nan'", NULL);
    rejected("drop inf", "drop fraction 'inf'", NULL);
    rejected("drop 0.5x", "drop fraction '0.5x'", NULL);
    rejected("drop 2 half", "drop fraction 'half'", NULL);
    rejected("drop 1e400", "drop fraction '1e400'", NULL);
    /* bad EMCY code */
    rejected("emcy 1 0x10000", "EMCY code '0x10000'", "0..0xFFFF");
    rejected("emcy 1 -5", "EMCY code '-5'", NULL);
    rejected("emcy 1 0x23g0", "EMCY code '0x23g0'", NULL);
    /* unknown action: named, and the known ones listed */
    rejected("dance 3", "unknown command 'dance'",
             "silence, restore, noheartbeat, stick, emcy, fault, drop, status, quit");
    rejected("Silence 3", "unknown command 'Silence'", NULL);
    rejected("3 silence", "unknown command '3'", NULL);
    /* wrong number of words */
    rejected("silence", "usage: silence NODE", NULL);
    rejected("silence 1 2", "usage: silence NODE", NULL);
    rejected("fault", "usage: fault NODE", NULL);
    rejected("noheartbeat 1 2", "usage: noheartbeat NODE", NULL);
    rejected("emcy 2", "usage: emcy NODE CODE [fault]", NULL);
    rejected("emcy 2 0x2310 now", "usage: emcy NODE CODE [fault]", NULL);
    rejected("drop", "usage: drop FRACTION | drop NODE FRACTION", NULL);
    rejected("drop 1 0.5 2", "usage: drop", NULL);
    rejected("status now", "usage: status", NULL);
    rejected("quit 1", "usage: quit", NULL);
    rejected("emcy 1 0x1000 fault extra", "too many words", NULL);
    /* a line longer than the parser takes */
    char longline[400];
    memset(longline, 'x', sizeof longline - 1);
    longline[sizeof longline - 1] = '\0';
    rejected(longline, "longer than 255 characters", NULL);
}

/* the message fits any buffer, or none at all */
static void message_buffers(void **state)
{
    (void)state;
    ks_action a;
    char small[8];
    memset(small, 'z', sizeof small);
    assert_int_equal(parse("dance 3", &a, small, sizeof small), -1);
    assert_int_equal(strlen(small), sizeof small - 1);
    assert_int_equal(parse("dance 3", &a, NULL, 0), -1);
    assert_int_equal(parse("silence 99", &a, small, 0), -1);
    assert_int_equal(small[0], 'u'); /* len 0: untouched */
}

static void inject_specs(void **state)
{
    (void)state;
    double t = -1.0;
    ks_action a;
    char err[300];
    assert_int_equal(ks_inject_parse("2.5:silence 3", &t, &a, err, sizeof err), 0);
    assert_true(t == 2.5);
    assert_int_equal(a.kind, KS_ACT_SILENCE);
    assert_int_equal(a.node, 3);
    assert_int_equal(ks_inject_parse("0:quit", &t, &a, err, sizeof err), 0);
    assert_true(t == 0.0);
    assert_int_equal(a.kind, KS_ACT_QUIT);
    assert_int_equal(ks_inject_parse(" 1 : emcy 2 0x2310 fault", &t, &a, err, sizeof err), 0);
    assert_true(t == 1.0);
    assert_int_equal(a.code, 0x2310);
    assert_int_equal(a.fault, 1);
    assert_int_equal(ks_inject_parse("4000:drop 0.1", &t, &a, err, sizeof err), 0);
    assert_true(t == 4000.0);

    const struct {
        const char *spec, *want1, *want2;
    } bad[] = {
        {"2.5", "is not T:ACTION", "'2.5'"},
        {"silence 3", "is not T:ACTION", NULL},
        {":silence 3", "no time before ':'", NULL},
        {"x:silence 3", "time 'x' is not 0..4000 s", NULL},
        {"-1:silence 3", "time '-1'", NULL},
        {"4000.5:silence 3", "time '4000.5'", NULL},
        {"nan:silence 3", "time 'nan'", NULL},
        {"inf:silence 3", "time 'inf'", NULL},
        {"2s:silence 3", "time '2s'", NULL},
        {"2.5:", "no action after ':'", NULL},
        {"2.5:  # nothing", "no action after ':'", NULL},
        {"2.5:silence 99", "inject '2.5:silence 99'", "node '99'"},
        {"1:drop 2", "drop fraction '2'", NULL},
        {"1:bogus", "unknown command 'bogus'", NULL},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        t = -7.0;
        err[0] = '\0';
        if (ks_inject_parse(bad[i].spec, &t, &a, err, sizeof err) != -1) fail_msg("'%s' accepted", bad[i].spec);
        if (strstr(err, bad[i].want1) == NULL || (bad[i].want2 != NULL && strstr(err, bad[i].want2) == NULL))
            fail_msg("'%s': message '%s'", bad[i].spec, err);
        assert_true(t == -7.0); /* untouched on error */
    }
}

static void canonical_text_round_trips(void **state)
{
    (void)state;
    const struct {
        const char *in, *out;
    } cases[] = {
        {"silence 3", "silence 3"},       {"restore all", "restore all"},     {"stick 24", "stick 24"},
        {"noheartbeat 2", "noheartbeat 2"},
        {"emcy 2 8976", "emcy 2 0x2310"}, {"emcy 2 0x2310 fault", "emcy 2 0x2310 fault"},
        {"emcy all 0xff00", "emcy all 0xFF00"}, {"fault 1", "fault 1"}, {"drop 0.1", "drop all 0.100"},
        {"drop 4 1", "drop 4 1.000"},     {"status", "status"},               {"quit", "quit"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ks_action a = parsed(cases[i].in), b;
        char text[96];
        ks_action_format(&a, text, sizeof text);
        assert_string_equal(text, cases[i].out);
        b = parsed(text); /* the canonical text parses back to the same action */
        assert_int_equal(b.kind, a.kind);
        assert_int_equal(b.node, a.node);
        assert_int_equal(b.code, a.code);
        assert_int_equal(b.fault, a.fault);
        assert_true(b.fraction == a.fraction);
    }
}

/* three drives on nodes 1..3 sending into one capture */
static capture bus;
static uint32_t bus_t;

static int bus_send(void *ctx, const ks_can_frame *f)
{
    (void)ctx;
    assert_true(bus.n < CAP_MAX);
    bus.t[bus.n] = bus_t;
    bus.f[bus.n++] = *f;
    return 0;
}

static ks_drive drives[3];

static void three_drives(void)
{
    memset(&bus, 0, sizeof bus);
    bus_t = 1000;
    for (int i = 0; i < 3; i++) {
        ks_drive_config c;
        fx_config(&c, (uint8_t)(i + 1), FX_TAU);
        ks_can_tx tx = {.send = bus_send, .ctx = NULL};
        ks_drive_init(&drives[i], &c, tx, bus_t);
    }
    bus.n = 0;
}

static void apply_to_one_or_all(void **state)
{
    (void)state;
    three_drives();
    ks_action a = parsed("silence 2");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_int_equal(drives[0].silenced + drives[1].silenced * 2 + drives[2].silenced * 4, 2);
    a = parsed("stick all");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_int_equal(drives[0].stuck + drives[1].stuck + drives[2].stuck, 3);
    a = parsed("drop 3 0.5");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_true(drives[0].drop == 0.0 && drives[1].drop == 0.0 && drives[2].drop == 0.5);
    a = parsed("emcy 1 0x2310");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_int_equal(bus.n, 1);
    assert_int_equal(bus.f[0].id, 0x081);
    a = parsed("emcy 3 0x4210 fault");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_int_equal(drives[2].state, KS_DS_FAULT_REACTION_ACTIVE);
    assert_int_equal(drives[2].error_code, 0x4210);
    a = parsed("fault 1");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_int_equal(drives[0].state, KS_DS_FAULT_REACTION_ACTIVE);
    assert_int_equal(drives[1].state, KS_DS_SWITCH_ON_DISABLED);
    a = parsed("noheartbeat 3");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_int_equal(drives[0].beat_muted + drives[1].beat_muted * 2 + drives[2].beat_muted * 4, 4);
    a = parsed("restore all");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    for (int i = 0; i < 3; i++)
        assert_true(!drives[i].silenced && !drives[i].beat_muted && !drives[i].stuck && drives[i].drop == 0.0);
    /* no such node: refused, nothing done */
    three_drives();
    a = parsed("silence 4");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), -1);
    for (int i = 0; i < 3; i++) assert_int_equal(drives[i].silenced, 0);
    a = parsed("fault 24");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), -1);
    /* status and quit are the caller's */
    ks_drive before[3];
    memcpy(before, drives, sizeof drives);
    a = parsed("status");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    a = parsed("quit");
    assert_int_equal(ks_action_apply(&a, drives, 3, bus_t), 0);
    assert_memory_equal(before, drives, sizeof drives);
    assert_int_equal(bus.n, 0);
}

static void status_line(void **state)
{
    (void)state;
    three_drives();
    bus.n = 0;
    ks_action a = parsed("silence 2");
    ks_action_apply(&a, drives, 3, bus_t);
    a = parsed("drop 3 0.25");
    ks_action_apply(&a, drives, 3, bus_t);
    a = parsed("emcy 1 0x2310");
    ks_action_apply(&a, drives, 3, bus_t);
    a = parsed("stick 3");
    ks_action_apply(&a, drives, 3, bus_t);
    a = parsed("noheartbeat 1");
    ks_action_apply(&a, drives, 3, bus_t);
    ks_can_frame f;
    ks_enc_nmt(&f, KS_NMT_START, 1);
    for (int i = 0; i < 3; i++) ks_drive_on_frame(&drives[i], &f, bus_t);
    char buf[512];
    ks_status_format(buf, sizeof buf, 42, drives, 3);
    /* out: 3 boot-ups + 1 EMCY; node 2 silenced: its NMT frame unseen, nothing sent since */
    assert_string_equal(buf, "frames in 42 out 4 (dropped 0, silenced 0, refused 0) sdo aborts 0 jumps 0 |"
                             " 1:O/SOD+noheartbeat+err2310 2:P/SOD+silent 3:P/SOD+stuck+drop0.25");
    /* too small a buffer: cut, terminated, never overrun */
    char small[20];
    ks_status_format(small, sizeof small, 42, drives, 3);
    assert_int_equal(strlen(small), sizeof small - 1);
    assert_memory_equal(small, buf, sizeof small - 1);
    ks_status_format(small, 1, 42, drives, 3);
    assert_int_equal(small[0], '\0');
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_action_of_the_help),   cmocka_unit_test(spacing_comments_and_blanks),
        cmocka_unit_test(malformed_lines_rejected),  cmocka_unit_test(message_buffers),
        cmocka_unit_test(inject_specs),              cmocka_unit_test(canonical_text_round_trips),
        cmocka_unit_test(apply_to_one_or_all),       cmocka_unit_test(status_line),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
