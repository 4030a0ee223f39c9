# tools/lcmrec: kinsync-lcmrec, the rig's LCM log recorder (lcm-logger with a deep queue).
LCMREC := $(BUILD)/rel/tools/lcmrec/kinsync-lcmrec

$(BUILD)/rel/tools/lcmrec/%.o: INCLUDES += -Ihost/common
$(LCMREC): $(call objs,rel,tools/lcmrec/lcmrec.cpp tools/lcmrec/recorder.cpp host/common/lcm_receiver_first.cpp)
	$(CXX) -o $@ $^ $(LCM_LIBS)

ALL_TARGETS += $(LCMREC)
HIL_DEPS += $(LCMREC)
