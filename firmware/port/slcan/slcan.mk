# firmware/port/slcan: SLCAN framing of CAN frames over a serial line, for the QEMU build of the
# MCU image (QEMU's netduinoplus2 has no CAN model); also cross-built for the Cortex-M4F.
SLCAN_SRC := $(wildcard firmware/port/slcan/*.c)
INCLUDES += -Ifirmware/port/slcan

$(BUILD)/arm/libksslcan.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(SLCAN_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libksslcan.a
