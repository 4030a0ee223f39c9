/* SDO server of the simulated drive: every object read and written, every abort code, NMT states. */
#include "fixture.h"

static fixture X;

typedef struct {
    uint16_t index;
    uint8_t sub;
    int size;
    uint32_t value;
} entry;

static void upload_every_object(void **state)
{
    (void)state;
    fx_init(&X);
    const uint32_t n = FX_NODE;
    const entry table[] = {
        {0x1000, 0, 4, 0x00020192}, {0x1001, 0, 1, 0}, {0x1017, 0, 2, 0},
        {0x1018, 0, 1, 4}, {0x1018, 1, 4, 0}, {0x1018, 2, 4, 0x4B534A53}, {0x1018, 3, 4, 1}, {0x1018, 4, 4, n},
        {0x1400, 0, 1, 2}, {0x1400, 1, 4, 0x200 + n}, {0x1400, 2, 1, 255},
        {0x1600, 0, 1, 2}, {0x1600, 1, 4, 0x60400010}, {0x1600, 2, 4, 0x607A0020},
        {0x1800, 0, 1, 2}, {0x1800, 1, 4, 0x180 + n}, {0x1800, 2, 1, 1},
        {0x1A00, 0, 1, 2}, {0x1A00, 1, 4, 0x60410010}, {0x1A00, 2, 4, 0x60640020},
        {0x603F, 0, 2, 0}, {0x6040, 0, 2, 0}, {0x6041, 0, 2, 0x0250},
        {0x6060, 0, 1, 0}, {0x6061, 0, 1, 0}, {0x6064, 0, 4, 0}, {0x606C, 0, 4, 0}, {0x607A, 0, 4, 0},
        {0x60C2, 0, 1, 2}, {0x60C2, 1, 1, 1}, {0x60C2, 2, 1, 0xFD}, {0x6502, 0, 4, 0x80},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        uint32_t v = 0xDEADBEEF;
        int size = -1;
        assert_int_equal(fx_read(&X, table[i].index, table[i].sub, &v, &size), 0);
        assert_int_equal(size, table[i].size);
        assert_int_equal(v, table[i].value);
    }
    /* command bytes of the responses by size */
    ks_sdo r;
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, &r), 1);
    assert_int_equal(r.command, 0x43);
    assert_int_equal(fx_sdo(&X, 0x40, 0x6041, 0, 0, &r), 1);
    assert_int_equal(r.command, 0x4B);
    assert_int_equal(fx_sdo(&X, 0x40, 0x6061, 0, 0, &r), 1);
    assert_int_equal(r.command, 0x4F);
    /* the upload request's unused bits and data do not matter */
    assert_int_equal(fx_sdo(&X, 0x41, 0x1000, 0, 0x12345678, &r), 1);
    assert_int_equal(r.command, 0x43);
    assert_int_equal(r.data, 0x00020192);
}

static void download_every_writable_object(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1017, 0, 2, 100), 0);
    assert_int_equal(fx_read_value(&X, 0x1017, 0), 100);

    assert_int_equal(fx_write(&X, 0x1400, 1, 4, 0x80000000u | (0x200 + FX_NODE)), 0);
    assert_int_equal(fx_read_value(&X, 0x1400, 1), 0x80000000u | (0x200 + FX_NODE));
    assert_int_equal(fx_write(&X, 0x1400, 1, 4, 0x200 + FX_NODE), 0);
    assert_int_equal(fx_write(&X, 0x1400, 2, 1, 1), 0);
    assert_int_equal(fx_read_value(&X, 0x1400, 2), 1);
    assert_int_equal(fx_write(&X, 0x1400, 2, 1, 254), 0);

    assert_int_equal(fx_write(&X, 0x1600, 0, 1, 0), 0);
    assert_int_equal(fx_read_value(&X, 0x1600, 0), 0);
    assert_int_equal(fx_write(&X, 0x1600, 1, 4, 0x60400010), 0);
    assert_int_equal(fx_write(&X, 0x1600, 2, 4, 0x607A0020), 0);
    assert_int_equal(fx_write(&X, 0x1600, 0, 1, 2), 0);
    assert_int_equal(fx_read_value(&X, 0x1600, 0), 2);

    assert_int_equal(fx_write(&X, 0x1800, 1, 4, 0xC0000000u | (0x180 + FX_NODE)), 0);
    assert_int_equal(fx_read_value(&X, 0x1800, 1), 0xC0000000u | (0x180 + FX_NODE));
    assert_int_equal(fx_write(&X, 0x1800, 1, 4, 0x180 + FX_NODE), 0);
    assert_int_equal(fx_write(&X, 0x1800, 2, 1, 0), 0);
    assert_int_equal(fx_write(&X, 0x1800, 2, 1, 240), 0);
    assert_int_equal(fx_read_value(&X, 0x1800, 2), 240);
    assert_int_equal(fx_write(&X, 0x1800, 2, 1, 1), 0);

    assert_int_equal(fx_write(&X, 0x1A00, 0, 1, 0), 0);
    assert_int_equal(fx_write(&X, 0x1A00, 1, 4, 0x60410010), 0);
    assert_int_equal(fx_write(&X, 0x1A00, 2, 4, 0x60640020), 0);
    assert_int_equal(fx_write(&X, 0x1A00, 0, 1, 2), 0);
    assert_int_equal(fx_read_value(&X, 0x1A00, 0), 2);

    assert_int_equal(fx_write(&X, 0x6060, 0, 1, 8), 0);
    assert_int_equal(fx_read_value(&X, 0x6060, 0), 8);
    assert_int_equal(fx_read_value(&X, 0x6061, 0), 8);

    assert_int_equal(fx_write(&X, 0x60C2, 1, 1, 10), 0);
    assert_int_equal(fx_write(&X, 0x60C2, 2, 1, 0xFD), 0); /* -3: 10 ms */
    assert_int_equal(fx_read_value(&X, 0x60C2, 1), 10);
    assert_int_equal(fx_read_value(&X, 0x60C2, 2), 0xFD);
    assert_int_equal(fx_write(&X, 0x60C2, 2, 1, 0x80), 0); /* -128 is in range */
    assert_int_equal(fx_write(&X, 0x60C2, 2, 1, 63), 0);
    assert_int_equal(fx_write(&X, 0x60C2, 2, 1, 0xFD), 0);

    /* controlword by SDO drives the state machine (pre-operational: no PDOs yet) */
    assert_int_equal(fx_write(&X, 0x6040, 0, 2, 0x06), 0);
    assert_int_equal(fx_read_value(&X, 0x6040, 0), 0x06);
    assert_int_equal(fx_read_value(&X, 0x6041, 0), 0x0231);

    assert_int_equal(fx_write(&X, 0x607A, 0, 4, (uint32_t)-1234), 0);
    assert_int_equal(fx_read_value(&X, 0x607A, 0), (uint32_t)-1234);
    assert_int_equal(fx_read_value(&X, 0x6064, 0), 0); /* not enabled: target ignored */

    /* size not indicated (0x22): taken as the object's size */
    assert_int_equal(fx_write(&X, 0x1017, 0, 0, 0x0000FFFF), 0);
    assert_int_equal(fx_read_value(&X, 0x1017, 0), 0xFFFF);
    /* data bytes beyond the indicated size are ignored */
    assert_int_equal(fx_write(&X, 0x6060, 0, 1, 0xABCDEF08), 0);
    assert_int_equal(fx_read_value(&X, 0x6061, 0), 8);
    assert_int_equal(X.d.stats.sdo_aborts, 0);
}

static void abort_write_read_only(void **state)
{
    (void)state;
    fx_init_tau(&X, 0.0);
    fx_enable(&X);
    fx_rpdo(&X, 0x0F, 777);
    fx_run(&X, 10000, 1000);
    const entry ro[] = {{0x1000, 0, 4, 0}, {0x1001, 0, 1, 0}, {0x1018, 0, 1, 0}, {0x1018, 1, 4, 0},
                        {0x1018, 4, 4, 0}, {0x1400, 0, 1, 0}, {0x1800, 0, 1, 0}, {0x603F, 0, 2, 0},
                        {0x6041, 0, 2, 0}, {0x6061, 0, 1, 0}, {0x6064, 0, 4, 0}, {0x606C, 0, 4, 0},
                        {0x60C2, 0, 1, 0}, {0x6502, 0, 4, 0}};
    for (size_t i = 0; i < sizeof ro / sizeof ro[0]; i++) {
        uint32_t before = fx_read_value(&X, ro[i].index, ro[i].sub);
        assert_int_equal(fx_write(&X, ro[i].index, ro[i].sub, ro[i].size, 0x11), KS_SDO_ABORT_READ_ONLY);
        assert_int_equal(fx_write(&X, ro[i].index, ro[i].sub, 0, 0x11), KS_SDO_ABORT_READ_ONLY);
        assert_int_equal(fx_read_value(&X, ro[i].index, ro[i].sub), before);
    }
    assert_int_equal(fx_read_value(&X, 0x6064, 0), 777);
    assert_int_equal(fx_read_value(&X, 0x6041, 0), 0x1237);
    assert_int_equal(X.d.stats.sdo_aborts, 2 * (sizeof ro / sizeof ro[0]));
    assert_int_equal(X.d.last_abort_code, KS_SDO_ABORT_READ_ONLY);
    assert_int_equal(X.d.last_abort_index, 0x6502);
}

static void abort_object_does_not_exist(void **state)
{
    (void)state;
    fx_init(&X);
    const uint16_t missing[] = {0x0000, 0x1002, 0x1005, 0x1014, 0x1401, 0x1601, 0x1801, 0x1A01, 0x2000,
                                0x6000, 0x6007, 0x605A, 0x6065, 0x607D, 0x6080, 0xFFFF};
    for (size_t i = 0; i < sizeof missing / sizeof missing[0]; i++) {
        assert_int_equal(fx_read(&X, missing[i], 0, NULL, NULL), KS_SDO_ABORT_NO_OBJECT);
        assert_int_equal(fx_write(&X, missing[i], 0, 4, 1), KS_SDO_ABORT_NO_OBJECT);
        assert_int_equal(fx_write(&X, missing[i], 1, 1, 1), KS_SDO_ABORT_NO_OBJECT);
    }
}

static void abort_subindex_does_not_exist(void **state)
{
    (void)state;
    fx_init(&X);
    const entry bad[] = {{0x1000, 1, 4, 0}, {0x1017, 1, 2, 0}, {0x1018, 5, 4, 0}, {0x1400, 3, 1, 0},
                         {0x1600, 3, 4, 0}, {0x1800, 3, 1, 0}, {0x1A00, 3, 4, 0}, {0x6040, 1, 2, 0},
                         {0x6060, 1, 1, 0}, {0x6064, 1, 4, 0}, {0x60C2, 3, 1, 0}, {0x60C2, 0xFF, 1, 0}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(fx_read(&X, bad[i].index, bad[i].sub, NULL, NULL), KS_SDO_ABORT_NO_SUBINDEX);
        assert_int_equal(fx_write(&X, bad[i].index, bad[i].sub, bad[i].size, 8), KS_SDO_ABORT_NO_SUBINDEX);
    }
    assert_int_equal(fx_read_value(&X, 0x6061, 0), 0);
}

static void abort_wrong_length(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1017, 0, 4, 100), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_write(&X, 0x1017, 0, 1, 100), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_read_value(&X, 0x1017, 0), 0);
    assert_int_equal(fx_write(&X, 0x6060, 0, 2, 8), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_write(&X, 0x6060, 0, 4, 8), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_read_value(&X, 0x6061, 0), 0);
    assert_int_equal(fx_write(&X, 0x1600, 1, 2, 0x0010), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_write(&X, 0x1A00, 0, 4, 2), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_write(&X, 0x1800, 2, 2, 1), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_write(&X, 0x6040, 0, 4, 6), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_write(&X, 0x6040, 0, 1, 6), KS_SDO_ABORT_LENGTH);
    assert_int_equal(X.d.state, KS_DS_SWITCH_ON_DISABLED);
    assert_int_equal(fx_write(&X, 0x607A, 0, 2, 6), KS_SDO_ABORT_LENGTH);
    assert_int_equal(fx_write(&X, 0x60C2, 1, 2, 10), KS_SDO_ABORT_LENGTH);
    assert_int_equal(X.d.last_abort_code, KS_SDO_ABORT_LENGTH);
}

static void abort_value_range(void **state)
{
    (void)state;
    fx_init(&X);
    const uint32_t modes[] = {0, 1, 3, 4, 6, 7, 9, 10, 0xFF, 0x80, 0x88};
    for (size_t i = 0; i < sizeof modes / sizeof modes[0]; i++)
        assert_int_equal(fx_write(&X, 0x6060, 0, 1, modes[i]), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_read_value(&X, 0x6061, 0), 0);
    assert_int_equal(fx_write(&X, 0x1600, 0, 1, 1), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1600, 0, 1, 3), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1A00, 0, 1, 1), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1A00, 0, 1, 8), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_read_value(&X, 0x1600, 0), 2);
    assert_int_equal(fx_write(&X, 0x1800, 2, 1, 241), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1800, 2, 1, 254), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1800, 2, 1, 255), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_read_value(&X, 0x1800, 2), 1);
    assert_int_equal(fx_write(&X, 0x1400, 2, 1, 241), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1400, 2, 1, 253), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1400, 1, 4, 0x200 + FX_NODE + 1), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1400, 1, 4, 0x20000000u | (0x200 + FX_NODE)), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1800, 1, 4, 0x180 + FX_NODE + 1), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x1800, 1, 4, 0x20000000u | (0x180 + FX_NODE)), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_read_value(&X, 0x1800, 1), 0x180 + FX_NODE);
    assert_int_equal(fx_write(&X, 0x60C2, 2, 1, 64), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_write(&X, 0x60C2, 2, 1, 127), KS_SDO_ABORT_VALUE);
    assert_int_equal(fx_read_value(&X, 0x60C2, 2), 0xFD);
}

static void abort_mapping(void **state)
{
    (void)state;
    fx_init(&X);
    assert_int_equal(fx_write(&X, 0x1600, 1, 4, 0x60410010), KS_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(fx_write(&X, 0x1600, 1, 4, 0x607A0020), KS_SDO_ABORT_NOT_MAPPABLE); /* swapped */
    assert_int_equal(fx_write(&X, 0x1600, 2, 4, 0x60400010), KS_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(fx_write(&X, 0x1600, 2, 4, 0x607A0010), KS_SDO_ABORT_NOT_MAPPABLE); /* 16 bits */
    assert_int_equal(fx_write(&X, 0x1A00, 1, 4, 0x60640020), KS_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(fx_write(&X, 0x1A00, 2, 4, 0x606C0020), KS_SDO_ABORT_NOT_MAPPABLE); /* velocity: not in the DBC */
    assert_int_equal(fx_write(&X, 0x1A00, 2, 4, 0), KS_SDO_ABORT_NOT_MAPPABLE);
    assert_int_equal(fx_read_value(&X, 0x1600, 1), 0x60400010);
    assert_int_equal(fx_read_value(&X, 0x1600, 2), 0x607A0020);
    assert_int_equal(fx_read_value(&X, 0x1A00, 1), 0x60410010);
    assert_int_equal(fx_read_value(&X, 0x1A00, 2), 0x60640020);
}

static void abort_command_specifier(void **state)
{
    (void)state;
    fx_init(&X);
    ks_sdo r;
    const uint8_t bad[] = {0x21, 0x20, 0x00, 0x10, 0x60, 0x70, 0xA0, 0xC0, 0xC4, 0xE0};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(fx_sdo(&X, bad[i], 0x1017, 0, 4, &r), 1);
        assert_int_equal(r.command, 0x80);
        assert_int_equal(r.data, KS_SDO_ABORT_COMMAND);
        assert_int_equal(r.index, 0x1017);
    }
    assert_int_equal(fx_read_value(&X, 0x1017, 0), 0);
    /* an abort from the client is not answered */
    assert_int_equal(fx_sdo(&X, 0x80, 0x1017, 0, 0x05040000, &r), 0);
}

static void answers_only_in_its_states(void **state)
{
    (void)state;
    fx_init(&X);
    ks_sdo r;
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, &r), 1); /* pre-operational */
    fx_nmt(&X, KS_NMT_START, FX_NODE);
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, &r), 1); /* operational */
    fx_nmt(&X, KS_NMT_STOP, FX_NODE);
    fx_clear(&X);
    assert_int_equal(fx_sdo(&X, 0x40, 0x1000, 0, 0, &r), 0); /* stopped: SDO is off */
    assert_int_equal(fx_sdo(&X, 0x2B, 0x1017, 0, 10, &r), 0);
    assert_int_equal(X.cap.n, 0);
    fx_nmt(&X, KS_NMT_PREOP, FX_NODE);
    assert_int_equal(fx_read_value(&X, 0x1017, 0), 0); /* the write while stopped did nothing */

    /* another node's request, and a request of the wrong length, get no answer */
    fx_clear(&X);
    ks_sdo s = {.command = 0x40, .index = 0x1000, .subindex = 0, .data = 0};
    ks_can_frame f;
    ks_enc_sdo(&f, KS_ID_SDO_RX, FX_NODE + 1, &s);
    fx_frame(&X, &f);
    ks_enc_sdo(&f, KS_ID_SDO_RX, FX_NODE, &s);
    f.dlc = 7;
    fx_frame(&X, &f);
    f.dlc = 9;
    fx_frame(&X, &f);
    assert_int_equal(X.cap.n, 0);
    assert_int_equal(X.d.stats.rx_ignored, 4); /* the stopped-state pair and the two lengths */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(upload_every_object),        cmocka_unit_test(download_every_writable_object),
        cmocka_unit_test(abort_write_read_only),      cmocka_unit_test(abort_object_does_not_exist),
        cmocka_unit_test(abort_subindex_does_not_exist), cmocka_unit_test(abort_wrong_length),
        cmocka_unit_test(abort_value_range),          cmocka_unit_test(abort_mapping),
        cmocka_unit_test(abort_command_specifier),    cmocka_unit_test(answers_only_in_its_states),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
