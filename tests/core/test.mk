# tests/core: planner behaviour (network, segments, limits, statuses), ASan + UBSan build.
CORE_TESTS := test_network test_segments test_limits test_planner test_profile test_lag test_sync
CORE_TEST_BINS := $(patsubst %,$(BUILD)/san/tests/core/%,$(CORE_TESTS))
SAN_LINK := -fsanitize=address,undefined

$(BUILD)/san/tests/core/%: $(BUILD)/san/tests/core/%.o $(call objs,san,$(CORE_SRC) $(ROBOT_C))
	$(CC) $(SAN_LINK) -o $@ $^ -lcmocka -lm

TESTS += $(CORE_TEST_BINS)
TEST_DEPS += $(CORE_TEST_BINS)
