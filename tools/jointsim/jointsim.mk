# tools/jointsim: simulated CiA 402 drives on SocketCAN (kinsync-jointsim), rel variant.
# drive.c and control.c use no OS call (unit-tested in tests/jointsim); main.c is the Linux side,
# on the posix port's batched SocketCAN access.
JOINTSIM_LIB_SRC := tools/jointsim/drive.c tools/jointsim/control.c
JOINTSIM_SRC := tools/jointsim/main.c $(JOINTSIM_LIB_SRC)
JOINTSIM := $(BUILD)/rel/tools/jointsim/kinsync-jointsim

# the robot tables' kinematics call ks_sincos (firmware/core/ks_math.c)
$(JOINTSIM): $(call objs,rel,$(JOINTSIM_SRC) firmware/port/posix/socketcan.c firmware/port/posix/lock_memory.c $(BUS_SRC) $(ROBOT_C) \
                            firmware/core/ks_math.c)
	$(CC) -o $@ $^ -lm

$(BUILD)/rel/tools/jointsim/main.o: INCLUDES += -Ifirmware/port/posix

ALL_TARGETS += $(JOINTSIM)
.PHONY: jointsim
jointsim: $(JOINTSIM)
