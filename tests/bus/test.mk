# tests/bus: the bus codecs against firmware/bus/kinsync.dbc (cantools, both directions, every
# message), link reassembly / task setup (CMocka), a 10^5-frame fuzz of every decoder and the time
# base across the clock wrap; which frames are period-bound.
# ASan + UBSan variant; run from the repo root.
BUSTEST_DIR := $(BUILD)/san/tests/bus
BUSTEST_OBJS = $(call objs,san,$(BUS_SRC) $(LINK_SRC))
BUSTEST_LDFLAGS := -fsanitize=address,undefined
BUSTEST_CLI := $(BUSTEST_DIR)/codec_cli
BUSTEST_CMOCKA := $(BUSTEST_DIR)/test_link $(BUSTEST_DIR)/test_link_fuzz $(BUSTEST_DIR)/test_time \
                  $(BUSTEST_DIR)/test_counts $(BUSTEST_DIR)/test_period_bound

$(BUSTEST_CLI): $(BUSTEST_DIR)/codec_cli.o $(BUSTEST_OBJS)
	$(CC) $(BUSTEST_LDFLAGS) $^ -o $@ -lm

$(BUSTEST_CMOCKA): $(BUSTEST_DIR)/%: $(BUSTEST_DIR)/%.o $(BUSTEST_OBJS)
	$(CC) $(BUSTEST_LDFLAGS) $^ -o $@ -lcmocka -lm

# the frame-by-frame checks it shares with the libFuzzer harness (tests/fuzz)
$(BUSTEST_DIR)/test_link_fuzz.o: INCLUDES += -Itests/fuzz
$(BUSTEST_DIR)/test_link_fuzz: $(call objs,san,tests/fuzz/link_checks.c tests/fuzz/fz_check.c)

# the script finds the venv (KS_VENV or ~/.cache/kinsync/venv) and $(BUSTEST_CLI) itself
TESTS += tests/bus/test_dbc_codecs.py $(BUSTEST_CMOCKA)
TEST_DEPS += $(BUSTEST_CLI) $(BUSTEST_CMOCKA)

.PHONY: test-bus
test-bus: $(BUSTEST_CLI) $(BUSTEST_CMOCKA)
	tests/run-all.sh tests/bus/test_dbc_codecs.py $(BUSTEST_CMOCKA)
