# firmware/bus: CAN frame type, bus ids and the joint-bus codecs (kinsync.dbc is their source).
BUS_SRC := $(wildcard firmware/bus/*.c)
BUS_DBC := firmware/bus/kinsync.dbc
INCLUDES += -Ifirmware/bus

$(BUILD)/arm/libksbus.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(BUS_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libksbus.a
