# tools/dlsstudy: how the float DLS solve was chosen (docs/planner.md, "The DLS solve").
#   make dls-study   ks_dls_solve and the candidates to replace it on the planner's systems against double
# DLS_SYSTEMS_SRC: those systems and their double reference
DLS_SYSTEMS_SRC := tools/dlsstudy/dls_systems.cpp tools/sim/scenarios.cpp $(TASK_SRC)
$(BUILD)/rel/tools/dlsstudy/%.o $(BUILD)/san/tools/dlsstudy/%.o: INCLUDES += -Itools/sim -Ihost/common
$(BUILD)/san/tools/sim/scenarios.o: INCLUDES += -Ihost/common
# the candidates are compared as written: no contraction of a*b+c into fma behind their back
$(BUILD)/rel/tools/dlsstudy/candidates.o: HOST_CXXFLAGS += -ffp-contract=off

DLS_STUDY := $(BUILD)/rel/tools/dlsstudy/kinsync-dls-study
$(DLS_STUDY): $(call objs,rel,tools/dlsstudy/dls_study.cpp tools/dlsstudy/candidates.cpp $(DLS_SYSTEMS_SRC)) \
              $(call objs,rel,$(CORE_SRC) $(ROBOT_C))
	$(CXX) -o $@ $^ -lm

ALL_TARGETS += $(DLS_STUDY)
.PHONY: dls-study
dls-study: $(DLS_STUDY)
	$(DLS_STUDY)
