# firmware/app: the control loop shared by every port.
APP_SRC := $(wildcard firmware/app/*.c)
INCLUDES += -Ifirmware/app

$(BUILD)/arm/libksapp.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(APP_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libksapp.a
