# tools/urdfgen: host tool, URDF -> C tables (ks_model). Built in the rel variant.
URDFGEN := $(BUILD)/rel/tools/urdfgen/urdfgen
URDFGEN_SRC := $(wildcard tools/urdfgen/*.cpp)
URDFGEN_OBJS := $(call objs,rel,$(URDFGEN_SRC))
URDFGEN_PKGS := urdfdom tinyxml console_bridge

# urdfdom, tinyxml and console_bridge headers (ks_model.h comes from INCLUDES: -Ifirmware/core)
$(BUILD)/rel/tools/urdfgen/%.o: HOST_CXXFLAGS += $(shell pkg-config --cflags $(URDFGEN_PKGS) 2>/dev/null)

$(URDFGEN): $(URDFGEN_OBJS)
	$(CXX) $^ -o $@ $$(pkg-config --libs $(URDFGEN_PKGS))

