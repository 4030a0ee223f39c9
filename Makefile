# kinsync: one entry point. Everything builds out of tree under $(BUILD).
SHELL := /bin/bash
.DEFAULT_GOAL := all
BUILD ?= build
PYTHON := /usr/bin/python3

CC := gcc
CXX := g++
FW_WARN := -std=c11 -Wall -Wextra -Werror -Wdouble-promotion -Wconversion -Wshadow
HOST_CXXFLAGS := -std=c++17 -Wall -Wextra -Werror -isystem /usr/include/eigen3
INCLUDES := -Ifirmware/core -I$(BUILD)/gen
# rel: optimized host build (demo, bench); san: ASan + UBSan host build (tests); tsan: ThreadSanitizer
# build (the tests of code shared by two threads, or an interrupt and the loop)
VFLAGS_rel := -O2 -g
VFLAGS_san := -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
VFLAGS_tsan := -O1 -g -fsanitize=thread -fno-omit-frame-pointer
VARIANTS := rel san tsan

DEPS_STAMP := $(BUILD)/.deps.stamp
$(DEPS_STAMP): tools/deps/install.sh tools/deps/venv.sh tools/deps/debian-packages.txt tools/deps/python-requirements.txt tools/hil/fetch-kernel.sh
	tools/deps/install.sh
	@mkdir -p $(@D) && touch $@

define variant_rules
$(BUILD)/$(1)/%.o: %.c | $(DEPS_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(FW_WARN) $$(VFLAGS_$(1)) $$(INCLUDES) -MMD -MP -c $$< -o $$@
$(BUILD)/$(1)/%.o: %.cpp | $(DEPS_STAMP)
	@mkdir -p $$(@D)
	$$(CXX) $$(HOST_CXXFLAGS) $$(VFLAGS_$(1)) $$(INCLUDES) -MMD -MP -c $$< -o $$@
endef
$(foreach v,$(VARIANTS),$(eval $(call variant_rules,$(v))))

# objects of sources $(2) in variant $(1)
objs = $(patsubst %.cpp,$(BUILD)/$(1)/%.o,$(patsubst %.c,$(BUILD)/$(1)/%.o,$(2)))

include lcmtypes/lcmtypes.mk
include firmware/core/core.mk
include tools/urdfgen/urdfgen.mk
include firmware/robots/robots.mk
include firmware/bus/bus.mk
include firmware/canopen/canopen.mk
include firmware/link/link.mk
include firmware/app/app.mk
include firmware/port/posix/posix.mk
include firmware/port/slcan/slcan.mk
include firmware/port/stm32f4/stm32f4.mk
include tools/sim/sim.mk
include host/taskgen/taskgen.mk
include host/gateway/gateway.mk
include host/vision/vision.mk
include tools/linksend/linksend.mk
include tools/lcmrec/lcmrec.mk
include tools/buscheck/buscheck.mk
include tools/kdlref/kdlref.mk
include tools/dlsstudy/dlsstudy.mk
include tools/pinbench/pinbench.mk
include tools/bench/bench.mk
include tools/jointsim/jointsim.mk
include tools/hil/hil.mk
include tools/spy/spy.mk
# last: test areas refer to the tools above
include tests/tests.mk

# keep intermediate objects and generated sources between runs
.SECONDARY:
.PHONY: all deps test demo bench clean
all: $(ALL_TARGETS)
	@$(MAKE_SIZE_REPORT)

# The carry task end to end on the rig (LCM -> gateway -> CAN -> firmware -> drives) and its report.
demo: $(HIL_DEPS) | $(DEPS_STAMP)
	BUILD=$(BUILD) tools/demo/demo.sh

deps:
	tools/deps/install.sh
	@mkdir -p $(BUILD) && touch $(DEPS_STAMP)

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
