# tools/pinbench: kinsync-bench-pinocchio, make bench's Pinocchio anchor (bench_pinocchio.cpp). Pinocchio
# comes from the PyPI wheel pin (cmeel: headers and libraries under the venv's cmeel.prefix), installed on
# demand into its own venv, not make deps' one: only make bench builds this. $(PIN) links to that prefix.
BENCH_VENV := $(or $(KS_BENCH_VENV),$(HOME)/.cache/kinsync/bench-venv)
PIN := $(BUILD)/pinocchio
PIN_STAMP := $(BUILD)/.pinocchio.stamp
$(PIN_STAMP): tools/deps/bench-requirements.txt tools/deps/venv.sh
	tools/deps/venv.sh "$(BENCH_VENV)" tools/deps/bench-requirements.txt
	@mkdir -p $(@D) && ln -sfn "$$("$(BENCH_VENV)/bin/python" -m cmeel cmake 2>/dev/null)" $(PIN)
	@touch $@

PIN_BENCH_SRC := tools/pinbench/bench_pinocchio.cpp tools/pinbench/pin_robot.cpp tools/bench/period_timing.cpp \
                 tools/sim/scenarios.cpp $(TASK_SRC)
PIN_BENCH := $(BUILD)/rel/tools/pinbench/kinsync-bench-pinocchio
# Pinocchio's CMake targets' definitions; NDEBUG because its asserts are costly
PIN_CFLAGS := -isystem $(PIN)/include -DNDEBUG -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION -DPINOCCHIO_WITH_URDFDOM \
              -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30

$(BUILD)/rel/tools/pinbench/%.o: INCLUDES += -Ihost/common -Itools/sim -Itools/bench
$(BUILD)/rel/tools/pinbench/%.o: HOST_CXXFLAGS += $(PIN_CFLAGS)
$(call objs,rel,tools/pinbench/bench_pinocchio.cpp tools/pinbench/pin_robot.cpp): $(PIN_STAMP)
$(PIN_BENCH): $(call objs,rel,$(PIN_BENCH_SRC)) $(call objs,rel,$(CORE_SRC) $(ROBOT_C))
	$(CXX) -o $@ $^ -L$(PIN)/lib -Wl,-rpath,$(abspath $(PIN))/lib -lpinocchio_parsers -lpinocchio_default -lm
