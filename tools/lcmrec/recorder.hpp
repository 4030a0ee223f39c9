// kinsync-lcmrec's one step: a received message into the log, byte for byte. It never decodes
// anything, so no message can confuse it; the only outside number it uses is the message's size.
#pragma once

#include <lcm/eventlog.h>
#include <lcm/lcm.h>

namespace ks::lcmrec {

struct Recorder {
    lcm_eventlog_t *log = nullptr;
    long messages = 0;         // written to the log
    long too_big = 0;          // skipped: larger than an event's int32 length can say (told once on stderr)
    bool write_failed = false;
};

// lcm_subscribe's handler; user is a Recorder.
void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user);

}  // namespace ks::lcmrec
