# firmware/port/posix: the firmware loop as a Linux program on SocketCAN (kinsync-fw).
FW_SRC := $(APP_SRC) $(CANOPEN_SRC) $(LINK_SRC) $(BUS_SRC) $(CORE_SRC) $(ROBOT_C)
FW_POSIX_SRC := $(wildcard firmware/port/posix/*.c)
FW_POSIX := $(BUILD)/rel/firmware/port/posix/kinsync-fw

$(FW_POSIX): $(call objs,rel,$(FW_POSIX_SRC) $(FW_SRC))
	$(CC) -o $@ $^ -lm

ALL_TARGETS += $(FW_POSIX)
