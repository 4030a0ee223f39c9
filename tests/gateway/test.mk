# tests/gateway: the gateway core without sockets (CMocka, ASan + UBSan): the LCM bounds check, pose conversion and forwarding,
# clock mapping, task upload, telemetry -> LCM, malformed and random input; the loop's priority below
# LCM's receive thread (test_rt); and kinsync-gateway's command
# line (test_cli.py finds the rel binary from the BUILD environment variable).
GW_TEST_DIR := $(BUILD)/san/tests/gateway
GW_TESTS := test_lcm_bounds test_pose test_clock test_task test_telemetry test_joints test_fuzz
GW_TEST_BINS := $(addprefix $(GW_TEST_DIR)/,$(GW_TESTS))
GW_RT_TEST := $(GW_TEST_DIR)/test_rt

$(GW_TEST_DIR)/%.o: INCLUDES += $(GATEWAY_INCLUDES) -Itests/gateway -Itests/unit
$(addsuffix .o,$(GW_TEST_BINS)): | $(LCMTYPES_CPP)
$(GW_TEST_BINS): $(GW_TEST_DIR)/%: $(GW_TEST_DIR)/%.o $(call objs,san,$(GATEWAY_LIB_SRC))
	$(CXX) -fsanitize=address,undefined -o $@ $^ -lcmocka -lm
# lcm_receiver_first against a real LCM instance's receive thread
$(GW_TEST_DIR)/test_rt: $(GW_TEST_DIR)/test_rt.o $(call objs,san,host/common/lcm_receiver_first.cpp)
	$(CXX) -fsanitize=address,undefined -o $@ $^ -lcmocka $(LCM_LIBS)

export BUILD
TESTS += $(GW_TEST_BINS) $(GW_RT_TEST) tests/gateway/test_cli.py
TEST_DEPS += $(GW_TEST_BINS) $(GW_RT_TEST) $(GATEWAY)

.PHONY: test-gateway
test-gateway: $(GW_TEST_BINS) $(GW_RT_TEST) $(GATEWAY)
	tests/run-all.sh $(GW_TEST_BINS) $(GW_RT_TEST) tests/gateway/test_cli.py
