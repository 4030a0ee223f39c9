# tests/app: the firmware app loop on an in-memory bus with simulated drives, ASan + UBSan build.
APP_TEST_BINS := $(BUILD)/san/tests/app/test_targets $(BUILD)/san/tests/app/test_loop
SAN_LINK := -fsanitize=address,undefined

$(BUILD)/san/tests/app/test_targets: $(BUILD)/san/tests/app/test_targets.o $(call objs,san,firmware/app/ks_targets.c $(CORE_SRC))
	$(CC) $(SAN_LINK) -o $@ $^ -lcmocka -lm

$(BUILD)/san/tests/app/%.o: INCLUDES += -Itools/jointsim -Itests/common
$(BUILD)/san/tests/app/test_loop: $(call objs,san,tests/app/test_loop.c tests/app/loop_rig.c tests/app/rig_carry.c tools/jointsim/drive.c $(FW_SRC))
	$(CC) $(SAN_LINK) -o $@ $^ -lcmocka -lm

TESTS += $(APP_TEST_BINS)
TEST_DEPS += $(APP_TEST_BINS)
