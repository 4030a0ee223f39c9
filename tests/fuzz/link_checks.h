/* The host-link and joint-bus codecs' invariants, frame by frame (docs/bus.md): what decodes re-encodes
 * to the same bytes, and the pose reassembly and the task setup account for every frame exactly as the
 * tables of docs/bus.md say. Shared by tests/bus/test_link_fuzz.c and the libFuzzer harness fuzz_link.c;
 * a broken invariant aborts (FZ_CHECK). */
#ifndef LINK_CHECKS_H
#define LINK_CHECKS_H

#include "ks_link.h"

/* Every host-link decoder on f: what decodes re-encodes to the same bytes (reserved bits aside). */
void link_check_decoders(const ks_can_frame *f);

/* Every joint-bus decoder of ks_cia.h on f: what decodes re-encodes to the same frame. */
void bus_check_decoders(const ks_can_frame *f);

/* Feeds f to the pose reassembly and checks what it did against docs/bus.md's table; returns its result. */
int link_check_rx_frame(ks_link_rx *rx, const ks_can_frame *f);

/* Feeds f to the task setup and checks it accepted or refused the frame as docs/bus.md says; returns its result. */
int link_check_setup_frame(ks_link_setup *s, const ks_can_frame *f);

#endif
