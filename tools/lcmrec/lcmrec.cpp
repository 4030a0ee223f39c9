// kinsync-lcmrec: records every LCM message into an LCM log file (lcm-logger's format). Unlike
// lcm-logger it lets LCM queue many messages for it: lcm-logger keeps LCM's default of 30, so a
// logger whose CPU is stopped for about 90 ms at the rig's ~330 messages/s loses some (docs/rig.md).
//
// usage: kinsync-lcmrec [--lcm-url URL] [--queue N] FILE   (SIGINT/SIGTERM: stop and close FILE)
// exit 1: FILE or LCM cannot be opened, or a write failed; 2: bad options. Messages are never decoded
// (recorder.hpp); one of 2 GiB or more, which an LCM log cannot hold, is skipped and counted.
#include <lcm/lcm.h>

#include "lcm_receiver_first.hpp"
#include "recorder.hpp"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

volatile std::sig_atomic_t g_stop = 0;

void on_signal(int) { g_stop = 1; }

[[noreturn]] void usage(const char *why)
{
    std::fprintf(stderr, "kinsync-lcmrec: %s\nusage: kinsync-lcmrec [--lcm-url URL] [--queue N] FILE\n", why);
    std::exit(2);
}

}  // namespace

int main(int argc, char **argv)
{
    const char *url = nullptr, *path = nullptr;
    long queue = 100000;
    for (int i = 1; i < argc; i++) {
        const std::string a = argv[i];
        if ((a == "--lcm-url" || a == "--queue") && i + 1 < argc) {
            const char *v = argv[++i];
            if (a == "--lcm-url") {
                url = v;
                continue;
            }
            char *end = nullptr;
            queue = std::strtol(v, &end, 10);
            if (*v == '\0' || *end != '\0' || queue < 1 || queue > 10000000)
                usage("--queue takes a whole number of messages from 1 to 10000000");
        } else if (a.rfind("--", 0) == 0) {
            usage(("unknown option " + a).c_str());
        } else if (!path) {
            path = argv[i];
        } else {
            usage("one log file only");
        }
    }
    if (!path) usage("no log file given");

    ks::lcmrec::Recorder r;
    r.log = lcm_eventlog_create(path, "w");
    if (!r.log) {
        std::fprintf(stderr, "kinsync-lcmrec: cannot write %s: %s\n", path, std::strerror(errno));
        return 1;
    }
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        std::fprintf(stderr, "kinsync-lcmrec: cannot open LCM (%s)\n", url ? url : "LCM_DEFAULT_URL or the default");
        return 1;
    }
    lcm_subscription_t *sub = lcm_subscribe(lcm, ".*", ks::lcmrec::on_message, &r);
    lcm_subscription_set_queue_capacity(sub, static_cast<int>(queue));
    if (const std::string rt = ks::lcm_receiver_first(); !rt.empty()) std::fprintf(stderr, "kinsync-lcmrec: %s\n", rt.c_str());
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr, "kinsync-lcmrec: recording to %s (queue %ld messages)\n", path, queue);
    while (!g_stop && !r.write_failed) lcm_handle_timeout(lcm, 200);
    while (!r.write_failed && lcm_handle_timeout(lcm, 0) > 0) {}  // what was queued at the stop
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    lcm_eventlog_destroy(r.log);
    if (r.write_failed) {
        std::fprintf(stderr, "kinsync-lcmrec: writing %s failed after %ld messages\n", path, r.messages);
        return 1;
    }
    if (r.too_big) std::fprintf(stderr, "kinsync-lcmrec: %ld messages too big for the log skipped\n", r.too_big);
    std::fprintf(stderr, "kinsync-lcmrec: %ld messages in %s\n", r.messages, path);
    return 0;
}
