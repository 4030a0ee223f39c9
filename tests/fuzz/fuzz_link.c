/* libFuzzer harness: host-link frames into the pose reassembly and the task setup, and through every
 * host-link and joint-bus decoder (firmware/link, firmware/bus). The input is a sequence of frames
 * (fuzz_input.h: 11 bytes each); every frame is checked as link_checks.h says, and the counters must
 * account for every frame of the input. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_input.h"
#include "fz_check.h"
#include "link_checks.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static ks_link_rx rx;
    static ks_link_setup setup;
    ks_link_rx_init(&rx);
    ks_link_setup_init(&setup);
    fz_input in = {data, size};
    uint32_t pose_frames = 0, task_frames = 0;
    while (fz_more(&in)) {
        ks_can_frame f = fz_frame(&in);
        pose_frames += link_check_rx_frame(&rx, &f) != -1;
        task_frames += link_check_setup_frame(&setup, &f) != -1;
        link_check_decoders(&f);
        bus_check_decoders(&f);
    }
    /* every pose frame was dropped and counted, or stored: in a completed pose, in a dropped partial
     * (1..3 parts) or in a pose still being assembled */
    uint32_t counted = 4 * rx.complete + rx.out_of_order + rx.bad_frame_id + rx.malformed, building = 0;
    for (int k = 0; k < KS_LINK_MAX_FRAMES; k++) building += rx.slot[k].next_part;
    FZ_CHECK(counted + building + rx.partial <= pose_frames && pose_frames <= counted + building + 3 * rx.partial);
    FZ_CHECK(setup.accepted + ks_link_setup_refused(&setup) == task_frames);
    return 0;
}
