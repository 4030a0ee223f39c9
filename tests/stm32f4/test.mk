# tests/stm32f4: the STM32F405 port's host-testable parts (CMocka, ASan + UBSan).
STM32F4_TESTS := $(BUILD)/san/tests/stm32f4/test_bxcan_timing $(BUILD)/san/tests/stm32f4/test_ring \
                 $(BUILD)/san/tests/stm32f4/test_bxcan $(BUILD)/san/tests/stm32f4/test_usart \
                 $(BUILD)/san/tests/stm32f4/test_rcc $(BUILD)/san/tests/stm32f4/test_systick \
                 $(BUILD)/san/tests/stm32f4/test_slcan_serial $(BUILD)/san/tests/stm32f4/test_usclock
$(STM32F4_TESTS): $(BUILD)/san/tests/stm32f4/%: $(BUILD)/san/tests/stm32f4/%.o $(call objs,san,$(STM32F4_SRC) $(SLCAN_SRC))
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka

# test_images.py boots both images in qemu-system-arm (BUILD from the environment)
export BUILD
TESTS += $(STM32F4_TESTS) tests/stm32f4/test_images.py tests/stm32f4/test_flash.sh
TEST_DEPS += $(STM32F4_TESTS) $(FW_IMAGE).elf $(FW_QEMU_IMAGE).elf
