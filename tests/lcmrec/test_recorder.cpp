/* kinsync-lcmrec's recording step (tools/lcmrec/recorder.hpp): issue 11's 24-byte OBJECT_POSES message,
 * an empty message, 100 KB of noise and a 63-character channel are logged byte for byte (read back with
 * LCM's own log reader); a message that claims 2 GiB, which an LCM log event cannot hold, is skipped and
 * counted without a byte of it read (ASan: its buffer is 1 byte). */
#include <csetjmp>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>
#include <vector>

#include "recorder.hpp"

extern "C" {
#include <cmocka.h>
}

namespace {

struct Sent {
    std::string channel;
    std::vector<uint8_t> data;
    int64_t utime;
};

void test_records_bytes_as_they_came(void **)
{
    char path[] = "/tmp/test_recorder_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    ks::lcmrec::Recorder r;
    r.log = lcm_eventlog_create(path, "w");
    assert_non_null(r.log);
    std::vector<Sent> sent = {
        {"OBJECT_POSES", {0x5b, 0xc2, 0xbe, 0x39, 0xfb, 0x6c, 0x50, 0xb3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80, 0, 0, 0}, 10},
        {"COMMAND", {}, 11},
        {"EE_STATE", std::vector<uint8_t>(100000), 12},
        {std::string(63, 'C'), {1, 2, 3}, 13},
    };
    for (size_t i = 0; i < sent[2].data.size(); i++) sent[2].data[i] = static_cast<uint8_t>(i * 2654435761u >> 24);
    for (auto &s : sent) {
        lcm_recv_buf_t rb{};
        rb.data = s.data.empty() ? nullptr : s.data.data();
        rb.data_size = static_cast<uint32_t>(s.data.size());
        rb.recv_utime = s.utime;
        ks::lcmrec::on_message(&rb, s.channel.c_str(), &r);
    }
    uint8_t one = 0;
    lcm_recv_buf_t huge{};
    huge.data = &one;
    huge.data_size = 0x80000000u;  // 2 GiB claimed, 1 byte there
    ks::lcmrec::on_message(&huge, "JOINT_STATE", &r);
    ks::lcmrec::on_message(&huge, "JOINT_STATE", &r);
    assert_int_equal(r.messages, 4);
    assert_int_equal(r.too_big, 2);
    assert_false(r.write_failed);
    lcm_eventlog_destroy(r.log);

    lcm_eventlog_t *in = lcm_eventlog_create(path, "r");
    assert_non_null(in);
    for (const auto &s : sent) {
        lcm_eventlog_event_t *e = lcm_eventlog_read_next_event(in);
        assert_non_null(e);
        assert_string_equal(e->channel, s.channel.c_str());
        assert_int_equal(e->timestamp, s.utime);
        assert_int_equal(e->datalen, s.data.size());
        assert_true(s.data.empty() || std::memcmp(e->data, s.data.data(), s.data.size()) == 0);
        lcm_eventlog_free_event(e);
    }
    assert_null(lcm_eventlog_read_next_event(in));
    lcm_eventlog_destroy(in);
    unlink(path);
}

}  // namespace

int main()
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_records_bytes_as_they_came)};
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
