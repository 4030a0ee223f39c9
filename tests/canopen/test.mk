# tests/canopen: the CANopen manager on an in-memory bus with scripted fake drives (CMocka, ASan + UBSan).
CANOPEN_TESTS := test_co_config test_co_sdo test_co_supervision test_cia402 test_co_fuzz
CANOPEN_TEST_DIR := $(BUILD)/san/tests/canopen
CANOPEN_TEST_BINS := $(addprefix $(CANOPEN_TEST_DIR)/,$(CANOPEN_TESTS))
CANOPEN_TEST_OBJS = $(CANOPEN_TEST_DIR)/co_fake.o $(call objs,san,$(CANOPEN_SRC) $(BUS_SRC))

$(CANOPEN_TEST_BINS): $(CANOPEN_TEST_DIR)/%: $(CANOPEN_TEST_DIR)/%.o $(CANOPEN_TEST_OBJS)
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka -lm

TESTS += $(CANOPEN_TEST_BINS)
TEST_DEPS += $(CANOPEN_TEST_BINS)

.PHONY: test-canopen
test-canopen: $(CANOPEN_TEST_BINS)
	tests/run-all.sh $(CANOPEN_TEST_BINS)
