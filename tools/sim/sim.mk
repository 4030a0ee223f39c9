# tools/sim: the in-process simulator (kinsync-sim) on the planner core.
# TASK_SRC: host/common's task motions and task-file parser, for every tool that reads task files
# (their objects need -Ihost/common; task_file.o knows the repo's host/tasks, see task_path).
TASK_SRC := host/common/task_motion.cpp host/common/task_file.cpp host/common/task_vision.cpp host/common/task_robot.cpp \
            host/common/json_fields.cpp
$(BUILD)/rel/host/common/%.o $(BUILD)/san/host/common/%.o: INCLUDES += -Ihost/common
$(BUILD)/rel/host/common/task_file.o $(BUILD)/san/host/common/task_file.o: HOST_CXXFLAGS += -DKS_TASK_DIR='"$(abspath host/tasks)"'

SIM_SRC := $(filter-out tools/sim/graspik.cpp,$(wildcard tools/sim/*.cpp)) $(TASK_SRC)
SIM := $(BUILD)/rel/tools/sim/kinsync-sim
CORE_LIB_SRC = $(CORE_SRC) $(ROBOT_C)

$(BUILD)/rel/tools/sim/%.o: INCLUDES += -Ihost/common
$(SIM): $(call objs,rel,$(SIM_SRC)) $(call objs,rel,$(CORE_LIB_SRC))
	$(CXX) -o $@ $^ -lm

# kinsync-graspik: grasp postures of task files by the core's IK (docs/tasks.md)
GRASPIK := $(BUILD)/rel/tools/sim/kinsync-graspik
$(GRASPIK): $(call objs,rel,tools/sim/graspik.cpp $(filter-out tools/sim/main.cpp,$(SIM_SRC)) $(CORE_LIB_SRC))
	$(CXX) -o $@ $^ -lm

ALL_TARGETS += $(SIM) $(GRASPIK)
.PHONY: sim
# The paper's scenarios on the planner core, its four combinations and the sync method, with every joint
# model and at the paper's own joint speed (tools/sim/sync_runs.sh, docs/synchrony.md).
sim: $(SIM) | $(DEPS_STAMP)
	rm -f $(BUILD)/sim/results*.json
	$(SIM) --out $(BUILD)/sim
	tools/sim/sync_runs.sh $(SIM) $(BUILD)/sim
	$(PYTHON) tools/report/sim_report.py $(BUILD)/sim $(BUILD)/report
	@echo "sim: open $(BUILD)/report/index.html (numbers: $(BUILD)/report/reproduction.json)"
