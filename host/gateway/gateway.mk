# host/gateway: kinsync-gateway, LCM <-> CAN bus (docs/gateway.md), rel variant.
# GATEWAY_CORE_SRC is the transport-free core (tests/gateway links it in the san variant);
# GATEWAY_LIB_SRC adds what it reuses: task files, host-link and joint-bus codecs, FK, the firmware's
# target rule (EE_STATE), robot tables.
GATEWAY_CORE_SRC := $(filter-out host/gateway/main.cpp,$(wildcard host/gateway/*.cpp))
GATEWAY_LIB_SRC = $(GATEWAY_CORE_SRC) $(TASK_SRC) $(LINK_SRC) $(BUS_SRC) firmware/canopen/ks_cia402.c firmware/app/ks_targets.c \
                  $(CORE_SRC) $(ROBOT_C)
GATEWAY := $(BUILD)/rel/host/gateway/kinsync-gateway
# the generated LCM C++ headers as system headers: -Werror is for our code
GATEWAY_INCLUDES := -Ihost/gateway -Ihost/common -Ifirmware/port/posix -isystem $(LCMTYPES_DIR)/cpp

$(BUILD)/rel/host/gateway/%.o $(BUILD)/san/host/gateway/%.o: INCLUDES += $(GATEWAY_INCLUDES)
$(call objs,rel,$(GATEWAY_CORE_SRC) host/gateway/main.cpp) $(call objs,san,$(GATEWAY_CORE_SRC)): | $(LCMTYPES_CPP)
$(GATEWAY): $(call objs,rel,host/gateway/main.cpp host/common/mono_clock.cpp host/common/lcm_receiver_first.cpp firmware/port/posix/socketcan.c firmware/port/posix/lock_memory.c \
                           $(GATEWAY_LIB_SRC))
	$(CXX) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(GATEWAY)
.PHONY: gateway
gateway: $(GATEWAY)
