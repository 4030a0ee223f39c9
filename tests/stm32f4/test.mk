# tests/stm32f4: the STM32F405 port's host-testable parts (CMocka, ASan + UBSan; the ring also under TSan).
STM32F4_TESTS := $(BUILD)/san/tests/stm32f4/test_bxcan_timing $(BUILD)/san/tests/stm32f4/test_ring \
                 $(BUILD)/san/tests/stm32f4/test_bxcan $(BUILD)/san/tests/stm32f4/test_usart \
                 $(BUILD)/san/tests/stm32f4/test_rcc $(BUILD)/san/tests/stm32f4/test_systick \
                 $(BUILD)/san/tests/stm32f4/test_slcan_serial $(BUILD)/san/tests/stm32f4/test_usclock
$(STM32F4_TESTS): $(BUILD)/san/tests/stm32f4/%: $(BUILD)/san/tests/stm32f4/%.o $(call objs,san,$(STM32F4_SRC) $(SLCAN_SRC))
	$(CC) -fsanitize=address,undefined -o $@ $^ -lcmocka
# the ring's two sides on two threads, under ThreadSanitizer
STM32F4_TSAN_TESTS := $(BUILD)/tsan/tests/stm32f4/test_ring_threads
$(STM32F4_TSAN_TESTS): $(BUILD)/tsan/tests/stm32f4/test_ring_threads.o $(BUILD)/tsan/firmware/port/stm32f4/ks_ring.o
	$(CC) -fsanitize=thread -pthread -o $@ $^ -lcmocka

# test_images.py boots both images in qemu-system-arm (BUILD from the environment)
export BUILD
TESTS += $(STM32F4_TESTS) $(STM32F4_TSAN_TESTS) tests/stm32f4/test_ring_capacity.sh tests/stm32f4/test_images.py tests/stm32f4/test_flash.sh
TEST_DEPS += $(STM32F4_TESTS) $(STM32F4_TSAN_TESTS) $(FW_IMAGE).elf $(FW_QEMU_IMAGE).elf
