# tests/app: the firmware app loop's pieces on an in-memory bus, ASan + UBSan build.
APP_TEST_BINS := $(BUILD)/san/tests/app/test_targets

$(BUILD)/san/tests/app/test_targets: $(BUILD)/san/tests/app/test_targets.o $(call objs,san,firmware/app/ks_targets.c $(CORE_SRC))
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka -lm

TESTS += $(APP_TEST_BINS)
TEST_DEPS += $(APP_TEST_BINS)
