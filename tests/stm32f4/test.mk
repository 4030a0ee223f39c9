# tests/stm32f4: the STM32F405 port's host-testable parts (CMocka, ASan + UBSan).
STM32F4_TESTS := $(BUILD)/san/tests/stm32f4/test_bxcan_timing $(BUILD)/san/tests/stm32f4/test_can_ring \
                 $(BUILD)/san/tests/stm32f4/test_bxcan
$(STM32F4_TESTS): $(BUILD)/san/tests/stm32f4/%: $(BUILD)/san/tests/stm32f4/%.o $(call objs,san,$(STM32F4_SRC))
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka

TESTS += $(STM32F4_TESTS)
TEST_DEPS += $(STM32F4_TESTS)
