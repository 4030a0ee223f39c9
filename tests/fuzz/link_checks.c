#include "link_checks.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fz_check.h"
#include "ks_cia.h"

static int same_bytes(const ks_can_frame *a, const ks_can_frame *b, const uint8_t *mask)
{
    if (a->id != b->id || a->dlc != b->dlc) return 0;
    for (int i = 0; i < 8; i++)
        if ((a->data[i] & mask[i]) != (b->data[i] & mask[i])) return 0;
    return 1;
}

static const uint8_t all[8] = {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF};

static void check_pose_part(const ks_can_frame *f)
{
    ks_link_pose_part p;
    ks_can_frame g;
    if (ks_link_dec_pose_part(f, &p) != 0) return;
    FZ_CHECK(p.part < 4);
    FZ_CHECK(isfinite(p.pos) && fabsf(p.pos) <= 2147.4837f);
    FZ_CHECK(isfinite(p.rot) && fabsf(p.rot) <= 3.2768f);
    FZ_CHECK(ks_link_enc_pose_part(&g, &p) == 0);
    int32_t raw = (int32_t)ks_get_u32(f->data + 2);
    if (p.part == KS_LINK_PART_STAMP || (raw < 16000000 && raw > -16000000)) {
        FZ_CHECK(same_bytes(&g, f, all)); /* positions below 16 m survive float exactly */
    } else {
        int64_t back = (int32_t)ks_get_u32(g.data + 2);
        FZ_CHECK(llabs(back - raw) <= 123); /* half a float ulp at 2 km (122 um) + rounding */
        const uint8_t rest[8] = {0xFF, 0xFF, 0, 0, 0, 0, 0xFF, 0xFF};
        FZ_CHECK(same_bytes(&g, f, rest));
    }
}

void link_check_decoders(const ks_can_frame *f)
{
    ks_can_frame g;
    ks_link_command c;
    if (ks_link_dec_command(f, &c) == 0) {
        (void)ks_link_cmd_name(c.command);
        (void)ks_link_param_name(c.param);
        (void)ks_link_command_check(&c);
        int rc = ks_link_enc_command(&g, &c);
        FZ_CHECK(rc == ((c.method <= 1 && c.network <= 1 && isfinite(c.value)) ? 0 : -1));
        if (rc == 0) FZ_CHECK(same_bytes(&g, f, all));
    }
    ks_link_task t;
    if (ks_link_dec_task(f, &t) == 0) {
        int rc = ks_link_enc_task(&g, &t);
        FZ_CHECK(rc == ((t.field <= 5 && isfinite(t.value)) ? 0 : -1));
        if (rc == 0) FZ_CHECK(same_bytes(&g, f, all));
    }
    check_pose_part(f);
    ks_link_status s;
    if (ks_link_dec_status(f, &s) == 0) {
        (void)ks_link_state_name(s.state);
        (void)ks_link_reason_name(s.reason);
        int rc = ks_link_enc_status(&g, &s);
        FZ_CHECK(rc == (s.state <= 6 ? 0 : -1));
        const uint8_t mask[8] = {0xFF, 0xFF, 0x07, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}; /* bits 19..23 reserved */
        if (rc == 0) FZ_CHECK(same_bytes(&g, f, mask));
    }
    ks_link_ee e;
    if (ks_link_dec_ee(f, &e) == 0) {
        FZ_CHECK(e.gain >= 1.0f && e.gain <= 1.65536f);
        int rc = ks_link_enc_ee(&g, &e);
        FZ_CHECK(rc == (isfinite(e.err_norm) ? 0 : -1));
        const uint8_t mask[8] = {0xFF, 0x01, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}; /* bits 9..15 reserved */
        if (rc == 0) FZ_CHECK(same_bytes(&g, f, mask));
    }
    ks_link_loop l;
    if (ks_link_dec_loop(f, &l) == 0) {
        FZ_CHECK(ks_link_enc_loop(&g, &l) == 0);
        FZ_CHECK(same_bytes(&g, f, all));
    }
    ks_link_fault x;
    if (ks_link_dec_fault(f, &x) == 0) {
        (void)ks_link_reason_name(x.reason);
        FZ_CHECK(ks_link_enc_fault(&g, &x) == 0);
        FZ_CHECK(same_bytes(&g, f, all));
    }
}

void bus_check_decoders(const ks_can_frame *f)
{
    ks_can_frame g;
    uint8_t a, b;
    if (ks_dec_nmt(f, &a, &b) == 0) {
        ks_enc_nmt(&g, a, b);
        FZ_CHECK(memcmp(g.data, f->data, 2) == 0);
    }
    if (ks_dec_heartbeat(f, &a, &b) == 0) {
        FZ_CHECK(a >= 1 && a <= KS_BUS_MAX_NODE);
        ks_enc_heartbeat(&g, a, b);
        FZ_CHECK(g.id == f->id && g.data[0] == f->data[0]);
    }
    ks_emcy e;
    if (ks_dec_emcy(f, &a, &e) == 0) {
        ks_enc_emcy(&g, a, &e);
        FZ_CHECK(same_bytes(&g, f, all));
    }
    const uint32_t sdo_bases[2] = {KS_ID_SDO_TX, KS_ID_SDO_RX};
    const uint32_t pdo_bases[2] = {KS_ID_TPDO1, KS_ID_RPDO1};
    for (int i = 0; i < 2; i++) {
        ks_sdo s;
        if (ks_dec_sdo(f, sdo_bases[i], &a, &s) == 0) {
            ks_enc_sdo(&g, sdo_bases[i], a, &s);
            FZ_CHECK(same_bytes(&g, f, all));
        }
        ks_pdo p;
        if (ks_dec_pdo(f, pdo_bases[i], &a, &p) == 0) {
            ks_enc_pdo(&g, pdo_bases[i], a, &p);
            FZ_CHECK(g.id == f->id && memcmp(g.data, f->data, 6) == 0);
        }
    }
}

/* The slots other than `keep` (or all, for keep >= KS_LINK_MAX_FRAMES) are as they were. */
static int other_slots_same(const ks_link_rx *a, const ks_link_rx *b, unsigned keep)
{
    for (unsigned k = 0; k < KS_LINK_MAX_FRAMES; k++)
        if (k != keep && memcmp(&a->slot[k], &b->slot[k], sizeof a->slot[k]) != 0) return 0;
    return 1;
}

int link_check_rx_frame(ks_link_rx *rx, const ks_can_frame *f)
{
    static ks_link_rx was;
    was = *rx;
    int rc = ks_link_rx_frame(rx, f);
    uint32_t malformed = rx->malformed - was.malformed, bad_id = rx->bad_frame_id - was.bad_frame_id;
    uint32_t ooo = rx->out_of_order - was.out_of_order, partial = rx->partial - was.partial;
    uint32_t complete = rx->complete - was.complete;
    if (f->id < KS_ID_LINK_POSE_X || f->id > KS_ID_LINK_POSE_STAMP) { /* not a pose id: not consumed */
        FZ_CHECK(rc == -1 && memcmp(&was, rx, sizeof was) == 0);
        return rc;
    }
    FZ_CHECK(rc == (complete == 1 ? 1 : 0));
    FZ_CHECK(malformed + bad_id + ooo + complete <= 1 && partial <= 1);
    if (f->dlc != 8 || f->data[1] >= KS_LINK_MAX_FRAMES) { /* dropped, no slot touched */
        FZ_CHECK(malformed == (f->dlc != 8) && bad_id == (f->dlc == 8) && ooo + partial + complete == 0);
        FZ_CHECK(other_slots_same(&was, rx, KS_LINK_MAX_FRAMES));
        return rc;
    }
    unsigned id = f->data[1], part = f->id - KS_ID_LINK_POSE_X;
    const ks_link_rx_slot *s0 = &was.slot[id], *s1 = &rx->slot[id];
    FZ_CHECK(other_slots_same(&was, rx, id) && malformed + bad_id == 0);
    int building = s0->next_part != 0;
    int continues = building && s0->next_part == part && s0->building.seq == f->data[0];
    if (part == KS_LINK_PART_X) { /* starts a pose; drops the one being built */
        FZ_CHECK(partial == (uint32_t)building && ooo + complete == 0);
        FZ_CHECK(s1->next_part == 1 && s1->building.seq == f->data[0] && s1->building.frame_id == id);
    } else if (!continues) { /* out of order: dropped with the pose being built */
        FZ_CHECK(ooo == 1 && partial == (uint32_t)building && complete == 0 && s1->next_part == 0);
    } else if (part == KS_LINK_PART_STAMP) { /* completes the pose: the newest of two */
        FZ_CHECK(complete == 1 && partial + ooo == 0 && s1->next_part == 0);
        FZ_CHECK(s1->n_complete == s0->n_complete + 1 && s1->n_held == (s0->n_held < 2 ? s0->n_held + 1 : 2));
        FZ_CHECK(memcmp(&s1->last[1], &s0->last[0], sizeof s1->last[1]) == 0);
        FZ_CHECK(s1->last[0].stamp_us == ks_get_u32(f->data + 2) && s1->last[0].frame_id == id);
        for (int k = 0; k < 3; k++) FZ_CHECK(isfinite(s1->last[0].p[k]) && isfinite(s1->last[0].rv[k]));
        FZ_CHECK(ks_link_rx_pose(rx, (uint8_t)id, 0) == &s1->last[0]);
    } else { /* the next part: stored */
        FZ_CHECK(partial + ooo + complete == 0 && s1->next_part == part + 1);
    }
    return rc;
}

/* accepted, then the refusal counters in the order docs/bus.md lists them */
static void setup_counts(const ks_link_setup *s, uint32_t c[7])
{
    c[0] = s->accepted;
    c[1] = s->malformed;
    c[2] = s->bad_n_ees;
    c[3] = s->bad_ee;
    c[4] = s->bad_field;
    c[5] = s->bad_frame_id;
    c[6] = s->bad_value;
}

int link_check_setup_frame(ks_link_setup *s, const ks_can_frame *f)
{
    static ks_link_setup was;
    was = *s;
    int rc = ks_link_setup_frame(s, f);
    if (f->id != KS_ID_LINK_TASK) {
        FZ_CHECK(rc == -1 && memcmp(&was, s, sizeof was) == 0);
        return rc;
    }
    uint8_t ee = f->data[0], frame_id = f->data[1], field = f->data[2], n_ees = f->data[3];
    uint32_t bits = ks_get_u32(f->data + 4);
    float value;
    memcpy(&value, &bits, sizeof value);
    /* accepted, or refused for the first reason of docs/bus.md's list that applies */
    int expect = f->dlc != 8                       ? 1
                 : (n_ees == 0 || n_ees > 8)      ? 2
                 : ee >= n_ees                    ? 3
                 : field > 5                      ? 4
                 : frame_id >= KS_LINK_MAX_FRAMES ? 5
                 : !isfinite(value)               ? 6
                                                  : 0;
    uint32_t before[7], after[7];
    setup_counts(&was, before);
    setup_counts(s, after);
    for (int k = 0; k < 7; k++) FZ_CHECK(after[k] == before[k] + (k == expect));
    FZ_CHECK(ks_link_setup_refused(s) == after[1] + after[2] + after[3] + after[4] + after[5] + after[6]);
    if (expect != 0) {
        FZ_CHECK(rc == 0 && s->n_ees == was.n_ees && s->ready == was.ready && s->version == was.version);
        FZ_CHECK(memcmp(s->ee, was.ee, sizeof s->ee) == 0);
        return rc;
    }
    FZ_CHECK(s->version == was.version + 1 && s->n_ees == n_ees);
    FZ_CHECK(s->resets == was.resets + (was.n_ees != 0 && was.n_ees != n_ees));
    int moved = was.n_ees == n_ees && was.ee[ee].have != 0 && was.ee[ee].frame_id != frame_id;
    FZ_CHECK(s->frame_changes == was.frame_changes + (uint32_t)moved);
    FZ_CHECK(s->ee[ee].frame_id == frame_id && (s->ee[ee].have & (1u << field)));
    FZ_CHECK(memcmp(&s->ee[ee].grasp[field], &value, sizeof value) == 0);
    int all_there = 1;
    for (unsigned i = 0; i < s->n_ees; i++) {
        all_there &= s->ee[i].have == 0x3F;
        for (int k = 0; k < 6; k++)
            if (s->ee[i].have & (1u << k)) FZ_CHECK(isfinite(s->ee[i].grasp[k]));
    }
    FZ_CHECK(s->ready == all_there && rc == s->ready);
    return rc;
}
