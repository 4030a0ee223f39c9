/* Receiver side of the host link: object-pose reassembly and the task-setup accumulator. */
#include "ks_link.h"

#include <string.h>

void ks_link_rx_init(ks_link_rx *rx) { memset(rx, 0, sizeof *rx); }

/* Drops the pose being assembled in slot s, if any. */
static void drop_building(ks_link_rx *rx, ks_link_rx_slot *s)
{
    if (s->next_part != 0) {
        rx->partial++;
        s->next_part = 0;
    }
}

int ks_link_rx_frame(ks_link_rx *rx, const ks_can_frame *f)
{
    if (f->id < KS_ID_LINK_POSE_X || f->id > KS_ID_LINK_POSE_STAMP) return -1;
    ks_link_pose_part p;
    if (ks_link_dec_pose_part(f, &p) != 0) {
        rx->malformed++;
        return 0;
    }
    if (p.frame_id >= KS_LINK_MAX_FRAMES) {
        rx->bad_frame_id++;
        return 0;
    }
    ks_link_rx_slot *s = &rx->slot[p.frame_id];
    ks_link_pose *b = &s->building;
    if (p.part == KS_LINK_PART_X) {
        drop_building(rx, s);
        memset(b, 0, sizeof *b);
        b->frame_id = p.frame_id;
        b->seq = p.seq;
    } else if (s->next_part != p.part || b->seq != p.seq) {
        rx->out_of_order++;
        drop_building(rx, s);
        return 0;
    }
    if (p.part == KS_LINK_PART_STAMP) {
        b->stamp_us = p.stamp_us;
        b->quality = p.quality;
        b->flags = p.flags;
        s->last[1] = s->last[0];
        s->last[0] = *b;
        if (s->n_held < 2) s->n_held++;
        s->n_complete++;
        s->next_part = 0;
        rx->complete++;
        return 1;
    }
    b->p[p.part] = p.pos;
    b->rv[p.part] = p.rot;
    s->next_part = (uint8_t)(p.part + 1);
    return 0;
}

const ks_link_pose *ks_link_rx_pose(const ks_link_rx *rx, uint8_t frame_id, unsigned age)
{
    if (frame_id >= KS_LINK_MAX_FRAMES || age >= rx->slot[frame_id].n_held) return NULL;
    return &rx->slot[frame_id].last[age];
}

uint32_t ks_link_rx_dropped(const ks_link_rx *rx)
{
    return rx->partial + rx->out_of_order + rx->bad_frame_id + rx->malformed;
}

void ks_link_setup_init(ks_link_setup *s) { memset(s, 0, sizeof *s); }

static bool all_present(const ks_link_setup *s)
{
    for (unsigned i = 0; i < s->n_ees; i++)
        if (s->ee[i].have != (1u << KS_LINK_N_FIELDS) - 1u) return false;
    return true;
}

int ks_link_setup_frame(ks_link_setup *s, const ks_can_frame *f)
{
    if (f->id != KS_ID_LINK_TASK) return -1;
    ks_link_task t;
    if (ks_link_dec_task(f, &t) != 0) {
        s->malformed++;
        return 0;
    }
    /* judge the whole frame first: a refused frame changes nothing but its counter */
    uint32_t bits;
    memcpy(&bits, &t.value, sizeof bits);
    if (t.n_ees == 0 || t.n_ees > KS_LINK_MAX_EES) { s->bad_n_ees++; return 0; }
    if (t.ee >= t.n_ees) { s->bad_ee++; return 0; }
    if (t.field >= KS_LINK_N_FIELDS) { s->bad_field++; return 0; }
    if (t.frame_id >= KS_LINK_MAX_FRAMES) { s->bad_frame_id++; return 0; }
    if (((bits >> 23) & 0xFFu) == 0xFFu) { s->bad_value++; return 0; }

    if (t.n_ees != s->n_ees) {
        if (s->n_ees != 0) s->resets++;
        memset(s->ee, 0, sizeof s->ee);
        s->n_ees = t.n_ees;
    }
    ks_link_setup_ee *e = &s->ee[t.ee];
    if (e->have != 0 && e->frame_id != t.frame_id) {
        s->frame_changes++;
        memset(e, 0, sizeof *e);
    }
    e->frame_id = t.frame_id;
    e->grasp[t.field] = t.value;
    e->have = (uint8_t)(e->have | (1u << t.field));
    s->accepted++;
    s->version++;
    s->ready = all_present(s);
    return s->ready ? 1 : 0;
}

uint32_t ks_link_setup_refused(const ks_link_setup *s)
{
    return s->malformed + s->bad_n_ees + s->bad_ee + s->bad_field + s->bad_frame_id + s->bad_value;
}
