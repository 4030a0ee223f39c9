# tests/stm32f4: the STM32F405 port's host-testable parts (CMocka, ASan + UBSan).
STM32F4_TESTS := $(BUILD)/san/tests/stm32f4/test_bxcan_timing $(BUILD)/san/tests/stm32f4/test_can_ring \
                 $(BUILD)/san/tests/stm32f4/test_bxcan $(BUILD)/san/tests/stm32f4/test_usart \
                 $(BUILD)/san/tests/stm32f4/test_rcc $(BUILD)/san/tests/stm32f4/test_systick
$(STM32F4_TESTS): $(BUILD)/san/tests/stm32f4/%: $(BUILD)/san/tests/stm32f4/%.o $(call objs,san,$(STM32F4_SRC))
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka

# test_image.sh boots $(BUILD)/fw/kinsync-stm32f405.elf in qemu-system-arm (BUILD from the environment)
export BUILD
TESTS += $(STM32F4_TESTS) tests/stm32f4/test_image.sh
TEST_DEPS += $(STM32F4_TESTS) $(FW_IMAGE).elf
