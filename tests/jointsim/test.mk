# tests/jointsim: the simulated drives (tools/jointsim) without SocketCAN: CMocka on an in-memory bus,
# ASan + UBSan; and kinsync-jointsim's command line (option errors, the no-CAN message).
JS_TEST_DIR := $(BUILD)/san/tests/jointsim
JS_TESTS := test_sdo test_nmt test_state test_csp test_faults test_fuzz test_control
JS_TEST_BINS := $(addprefix $(JS_TEST_DIR)/,$(JS_TESTS))
JS_TEST_OBJS := $(call objs,san,$(JOINTSIM_LIB_SRC) $(BUS_SRC) $(ROBOT_C) firmware/core/ks_math.c)

$(JS_TEST_DIR)/%.o: INCLUDES += -Itools/jointsim
$(JS_TEST_BINS): $(JS_TEST_DIR)/%: $(JS_TEST_DIR)/%.o $(JS_TEST_OBJS)
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka -lm

# test_cli.sh finds $(BUILD)/rel/tools/jointsim/kinsync-jointsim from the BUILD environment variable
export BUILD
TESTS += $(JS_TEST_BINS) tests/jointsim/test_cli.sh
TEST_DEPS += $(JS_TEST_BINS) $(JOINTSIM)

.PHONY: test-jointsim
test-jointsim: $(JS_TEST_BINS) $(JOINTSIM)
	tests/run-all.sh $(JS_TEST_BINS) tests/jointsim/test_cli.sh
