# tests/posix: kinsync-fw's command line (test_cli.sh finds the binary from the BUILD environment
# variable) and its transmit queue on a socket pair (CMocka, ASan + UBSan).
POSIX_TESTS := $(BUILD)/san/tests/posix/test_socketcan_queue
$(BUILD)/san/tests/posix/%.o: INCLUDES += -Ifirmware/port/posix
$(POSIX_TESTS): $(BUILD)/san/tests/posix/%: $(BUILD)/san/tests/posix/%.o $(BUILD)/san/firmware/port/posix/socketcan.o
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka

export BUILD
TESTS += $(POSIX_TESTS) tests/posix/test_cli.sh
TEST_DEPS += $(POSIX_TESTS) $(FW_POSIX)
