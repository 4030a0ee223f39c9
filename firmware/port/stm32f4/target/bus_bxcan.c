/* The board's bus: CAN1 (bxCAN) on PB8 (RX) and PB9 (TX), AF9, at 1 Mbit/s through a transceiver;
 * the console on USART1 at 115200 baud. */
#include <stdio.h>

#include "board.h"
#include "ks_bxcan.h"
#include "ks_serial.h"

#define CAN1 ((ks_bxcan_regs *)0x40006400u)
#define GPIOB_MODER (*(volatile uint32_t *)0x40020400u)
#define GPIOB_AFRH (*(volatile uint32_t *)0x40020424u)
#define CAN1_TX_IRQ 19u
#define CAN1_RX0_IRQ 20u
#define BITRATE 1000000u

static ks_serial *console;
static ks_bxcan can;

const char ks_board_bus_name[] = "bxCAN1 at 1 Mbit/s (PB8 RX, PB9 TX)";

void ks_can1_tx_handler(void);
void ks_can1_tx_handler(void) { ks_bxcan_tx_isr(&can); }
void ks_can1_rx0_handler(void);
void ks_can1_rx0_handler(void) { ks_bxcan_rx0_isr(&can); }

static void pend_tx(void *ctx)
{
    (void)ctx;
    ks_nvic_pend(CAN1_TX_IRQ);
}

void ks_board_console_start(const ks_clocks *clk)
{
    console = ks_board_usart1_start(clk, 115200u);
}

void ks_board_console(const char *text, unsigned n)
{
    if (!ks_serial_room(console, n + 2u)) return;
    ks_serial_write(console, text, n);
    ks_serial_write(console, "\r\n", 2u);
}

int ks_board_bus_start(const ks_clocks *clk, const char **why)
{
    KS_RCC->AHB1ENR |= 1u << 1;  /* GPIOB */
    KS_RCC->APB1ENR |= 1u << 25; /* CAN1 */
    GPIOB_MODER = (GPIOB_MODER & ~(0xFu << 16)) | (0xAu << 16); /* PB8, PB9: alternate function */
    GPIOB_AFRH = (GPIOB_AFRH & ~0xFFu) | 0x99u;                   /* AF9: CAN1 */
    ks_bxcan_timing t;
    if (ks_bxcan_timing_for(clk->apb1_hz, BITRATE, &t) != 0) {
        *why = "no 1 Mbit/s bit timing from this APB1 clock";
        return -1;
    }
    can.pend_tx = pend_tx;
    if (ks_bxcan_init(&can, CAN1, &t, ks_bxcan_firmware_ids, ks_bxcan_firmware_ids_n) != 0) {
        *why = "bxCAN1 did not initialise (no transceiver, or CAN RX not recessive)";
        return -1;
    }
    ks_nvic_enable(CAN1_TX_IRQ);
    ks_nvic_enable(CAN1_RX0_IRQ);
    return 0;
}

int ks_board_bus_open(void) { return 1; }

int ks_board_bus_send(void *ctx, const ks_can_frame *f)
{
    (void)ctx;
    return ks_bxcan_send(&can, f);
}

void ks_board_bus_new_period(void) { ks_bxcan_new_period(&can); }

int ks_board_bus_recv(ks_can_frame *f) { return ks_bxcan_recv(&can, f); }

int ks_board_bus_idle(void) { return ks_ring_count(&can.rx) == 0; }

void ks_board_bus_poll(uint32_t now_us) { ks_bxcan_poll(&can, now_us); }

void ks_board_bus_status(char *buf, unsigned n)
{
    ks_bxcan_counters *c = &can.n;
    snprintf(buf, n, "can tx %lu failed %lu refused %lu stale %lu rx %lu dropped %lu overruns %lu | tec %u rec %u"
             " | bus-off %lu",
             (unsigned long)ks_shared_count_get(&c->tx_ok), (unsigned long)ks_shared_count_get(&c->tx_failed),
             (unsigned long)c->tx_refused, (unsigned long)ks_shared_count_get(&c->tx_stale),
             (unsigned long)ks_shared_count_get(&c->rx), (unsigned long)ks_shared_count_get(&c->rx_dropped),
             (unsigned long)ks_shared_count_get(&c->rx_overruns), c->tec, c->rec, (unsigned long)c->bus_off);
}
