# firmware/canopen: the CANopen manager of the joint bus (SDO client, NMT/heartbeat, EMCY, CiA 402, PDOs).
# Host variants are built by the test areas; libkscanopen.a is the Cortex-M4F cross-check.
CANOPEN_SRC := $(wildcard firmware/canopen/*.c)
INCLUDES += -Ifirmware/canopen

$(BUILD)/arm/libkscanopen.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(CANOPEN_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libkscanopen.a
