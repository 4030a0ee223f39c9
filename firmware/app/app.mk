# firmware/app: the control loop shared by every port.
APP_SRC := $(wildcard firmware/app/*.c)
INCLUDES += -Ifirmware/app
