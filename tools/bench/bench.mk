# tools/bench: make bench prints planner period timings, ours against a KDL baseline, then ours against
# the same step on Pinocchio (tools/pinbench: kinsync-bench-pinocchio, its own process), then the
# period's instructions and estimated cycles on the STM32F405 image in QEMU (image_bench.py), then
# kinsync-vision's latency and accuracy on the synthetic camera (vision_bench.cpp), and last the
# performance goals from those outputs and the DLS study's (goals.py; the outputs stay in build/bench).
BENCH_SRC := tools/bench/bench.cpp tools/bench/period_timing.cpp tools/sim/scenarios.cpp $(TASK_SRC) $(KDLREF_SRC)
BENCH := $(BUILD)/rel/tools/bench/kinsync-bench

$(BUILD)/rel/tools/bench/%.o: INCLUDES += -Ihost/common -Itools/sim
$(BUILD)/rel/tools/bench/%.o: HOST_CXXFLAGS += $(KDLREF_CFLAGS)
$(BENCH): $(call objs,rel,$(BENCH_SRC)) $(call objs,rel,$(CORE_SRC) $(ROBOT_C))
	$(CXX) -o $@ $^ $(KDLREF_LIBS) -lm

VISION_BENCH := $(BUILD)/rel/tools/bench/kinsync-vision-bench
$(BUILD)/rel/tools/bench/vision_bench.o: INCLUDES += $(VISION_INCLUDES)
$(BUILD)/rel/tools/bench/vision_bench.o: | $(LCMTYPES_CPP)
$(VISION_BENCH): $(call objs,rel,tools/bench/vision_bench.cpp $(VISION_LIB_SRC))
	$(CXX) -o $@ $^ $(OPENCV_LIBS) -lm

.PHONY: bench
BENCH_OUT := $(BUILD)/bench
bench: $(BENCH) $(PIN_BENCH) $(FW_BENCH_IMAGE).elf $(VISION_BENCH) $(DLS_STUDY)
	@mkdir -p $(BENCH_OUT)
	set -o pipefail; $(BENCH) | tee $(BENCH_OUT)/host.txt
	@echo
	set -o pipefail; $(PIN_BENCH) | tee $(BENCH_OUT)/pinocchio.txt
	@echo
	set -o pipefail; tools/bench/image_bench.py $(FW_BENCH_IMAGE).elf | tee $(BENCH_OUT)/image.txt
	@echo
	$(VISION_BENCH)
	@echo
	$(DLS_STUDY) > $(BENCH_OUT)/dls.txt
	tools/bench/goals.py $(BENCH_OUT)
