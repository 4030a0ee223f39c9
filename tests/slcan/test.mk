# tests/slcan: the SLCAN codec (CMocka, ASan + UBSan).
SLCAN_TEST := $(BUILD)/san/tests/slcan/test_slcan
$(SLCAN_TEST): $(call objs,san,tests/slcan/test_slcan.c $(SLCAN_SRC))
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka

TESTS += $(SLCAN_TEST)
TEST_DEPS += $(SLCAN_TEST)
