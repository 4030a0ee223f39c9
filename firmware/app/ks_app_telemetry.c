/* Telemetry to the gateway, once per period. */
#include "ks_app_internal.h"

static void send(ks_app *a, int encoded, const ks_can_frame *f)
{
    if (encoded == 0) a->tx.send(a->tx.ctx, f);
}

static uint16_t clamp16(uint32_t v) { return (uint16_t)(v > 65535u ? 65535u : v); }

void ks_app_telemetry(ks_app *a)
{
    ks_can_frame f;
    ks_link_status st = {a->state, a->reason, a->fault_node, a->pl.params.method == KS_METHOD_SUBBASE,
                         a->pl.params.network, a->task_ok, a->sync_us};
    send(a, ks_link_enc_status(&f, &st), &f);
    if (a->state == KS_LINK_STATE_RUN || a->state == KS_LINK_STATE_HOLD) {
        const ks_report *r = &a->pl.report;
        for (uint8_t i = 0; i < a->cfg.model->n_ees; i++) {
            float gain = r->gain[i] > KS_LINK_GAIN_MAX ? KS_LINK_GAIN_MAX : r->gain[i]; /* saturated, not dropped */
            ks_link_ee e = {i, r->winner[i], gain, r->err_norm[i]};
            send(a, ks_link_enc_ee(&f, &e), &f);
        }
    }
    ks_link_loop l = {a->n.loop_time_us, clamp16(a->n.overruns), clamp16(a->n.rx_unknown + a->n.rx_malformed),
                      clamp16(ks_link_rx_dropped(&a->rx))};
    send(a, ks_link_enc_loop(&f, &l), &f);
}
