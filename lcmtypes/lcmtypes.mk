# lcmtypes: C, C++, Java and Python generated from lcmtypes/*.lcm by lcm-gen under $(BUILD)/lcmtypes/,
# the Java classes compiled into the jar lcm-spy loads (make spy); beside the C++ and Python types, the
# messages' layout for the bounds checks before decoding (lcm_schema.py, docs/lcm.md).
#   $(LCMTYPES_CPP)   stamp: C++ headers in $(BUILD)/lcmtypes/cpp/kinsync/*.hpp (-I$(BUILD)/lcmtypes/cpp),
#                     the layout in $(BUILD)/lcmtypes/cpp/ks_lcm_schema.hpp (for host/gateway/lcm_bounds.hpp)
#   $(LCMTYPES_C)     stamp: C sources and headers in $(BUILD)/lcmtypes/c/
#   $(LCMTYPES_PY)    stamp: Python package in $(BUILD)/lcmtypes/python/kinsync/, the layout in
#                     $(BUILD)/lcmtypes/python/ks_lcm_schema.py (for tools/report/lcm_bounds.py)
#   $(LCMTYPES_JAR)   the jar
# Link C++ users with $(LCM_LIBS).
LCMTYPES_SRC := $(wildcard lcmtypes/*.lcm)
LCMTYPES_DIR := $(BUILD)/lcmtypes
LCMTYPES_CPP := $(LCMTYPES_DIR)/cpp/.stamp
LCMTYPES_C := $(LCMTYPES_DIR)/c/.stamp
LCMTYPES_PY := $(LCMTYPES_DIR)/python/.stamp
LCMTYPES_JAR := $(LCMTYPES_DIR)/kinsync_lcmtypes.jar
LCM_JAR := /usr/share/java/lcm.jar
LCM_LIBS := -llcm

LCM_SCHEMA := lcmtypes/lcm_schema.py

$(LCMTYPES_CPP): $(LCMTYPES_SRC) $(LCM_SCHEMA) | $(DEPS_STAMP)
	@rm -rf $(@D) && mkdir -p $(@D)
	lcm-gen -x --cpp-hpath $(@D) $(LCMTYPES_SRC)
	$(PYTHON) $(LCM_SCHEMA) --cpp $(@D)/ks_lcm_schema.hpp $(LCMTYPES_SRC)
	@touch $@
$(LCMTYPES_C): $(LCMTYPES_SRC) | $(DEPS_STAMP)
	@rm -rf $(@D) && mkdir -p $(@D)
	lcm-gen -c --c-cpath $(@D) --c-hpath $(@D) $(LCMTYPES_SRC)
	@touch $@
$(LCMTYPES_PY): $(LCMTYPES_SRC) lcmtypes/lcmtypes.mk $(LCM_SCHEMA) | $(DEPS_STAMP)
	@rm -rf $(@D) && mkdir -p $(@D)
	lcm-gen -p --ppath $(@D) $(LCMTYPES_SRC)
	@# lcm-gen 1.3.1 decodes boolean arrays into a one-shot map object on Python 3: make it a list
	sed -i 's/= map(bool, \(.*\))$$/= list(map(bool, \1))/' $(@D)/kinsync/*.py
	$(PYTHON) $(LCM_SCHEMA) --py $(@D)/ks_lcm_schema.py $(LCMTYPES_SRC)
	@touch $@
$(LCMTYPES_JAR): $(LCMTYPES_SRC) | $(DEPS_STAMP)
	@rm -rf $(LCMTYPES_DIR)/java && mkdir -p $(LCMTYPES_DIR)/java/classes
	lcm-gen -j --jpath $(LCMTYPES_DIR)/java $(LCMTYPES_SRC)
	javac -nowarn -cp $(LCM_JAR) -d $(LCMTYPES_DIR)/java/classes $(LCMTYPES_DIR)/java/kinsync/*.java
	jar cf $@ -C $(LCMTYPES_DIR)/java/classes .

ALL_TARGETS += $(LCMTYPES_CPP) $(LCMTYPES_C) $(LCMTYPES_PY) $(LCMTYPES_JAR)
.PHONY: lcmtypes
lcmtypes: $(LCMTYPES_CPP) $(LCMTYPES_C) $(LCMTYPES_PY) $(LCMTYPES_JAR)
