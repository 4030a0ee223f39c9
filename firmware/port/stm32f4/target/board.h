/* What main.c needs from the image's CAN bus and console; one implementation per image:
 * bus_bxcan.c (the board: CAN1 on bxCAN, the console on USART1) and bus_slcan.c (the QEMU build:
 * CAN as SLCAN on USART1, console lines on the same line, which slcand ignores). */
#ifndef KS_BOARD_H
#define KS_BOARD_H

#include <stdint.h>

#include "ks_can.h"
#include "ks_rcc.h"
#include "ks_serial.h"

#define KS_NVIC_ISER ((volatile uint32_t *)0xE000E100u)
#define KS_NVIC_ISPR ((volatile uint32_t *)0xE000E200u)
#define KS_RCC ((ks_rcc_regs *)0x40023800u)
#define KS_USART1 ((ks_usart_regs *)0x40011000u)

static inline void ks_nvic_enable(unsigned irq) { KS_NVIC_ISER[irq / 32u] = 1u << (irq % 32u); }
static inline void ks_nvic_pend(unsigned irq) { KS_NVIC_ISPR[irq / 32u] = 1u << (irq % 32u); }

/* USART1 on PA9 (TX) and PA10 (RX), AF7, 8N1 at baud, driven by its interrupt (board.c). */
ks_serial *ks_board_usart1_start(const ks_clocks *clk, uint32_t baud);

extern const char ks_board_bus_name[];

/* The console, started first; a line (no line end) is queued whole or dropped. */
void ks_board_console_start(const ks_clocks *clk);
void ks_board_console(const char *line, unsigned n);

/* The bus: 0, or -1 with a reason for the console. */
int ks_board_bus_start(const ks_clocks *clk, const char **why);

/* 1 once frames may flow (bxCAN: at once; SLCAN: the host opened the channel). */
int ks_board_bus_open(void);

int ks_board_bus_send(void *ctx, const ks_can_frame *f); /* for ks_can_tx */
void ks_board_bus_new_period(void);                      /* before a period's frames: drop the past periods' */
int ks_board_bus_recv(ks_can_frame *f);                  /* 1 and a frame, 0 if none */
int ks_board_bus_idle(void);                             /* nothing received waits (call with interrupts off) */
void ks_board_bus_poll(uint32_t now_us);                 /* error counters, bus-off recovery */
void ks_board_bus_status(char *buf, unsigned n);         /* the bus's counters for the status line */

#endif
