#include "recorder.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace ks::lcmrec {

void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    auto *r = static_cast<Recorder *>(user);
    if (rbuf->data_size > INT32_MAX) {  // the log's data length is an int32: a cast would go negative
        if (r->too_big++ == 0)
            std::fprintf(stderr, "kinsync-lcmrec: a message of %u bytes on %s skipped: an LCM log event holds at most %d "
                                 "(further ones are counted)\n", rbuf->data_size, channel, INT32_MAX);
        return;
    }
    lcm_eventlog_event_t ev{};
    ev.timestamp = rbuf->recv_utime;
    ev.channellen = static_cast<int32_t>(std::strlen(channel));
    ev.channel = const_cast<char *>(channel);
    ev.datalen = static_cast<int32_t>(rbuf->data_size);
    ev.data = rbuf->data;
    if (lcm_eventlog_write_event(r->log, &ev) != 0) r->write_failed = true;
    r->messages++;
}

}  // namespace ks::lcmrec
