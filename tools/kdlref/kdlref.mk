# tools/kdlref: Orocos KDL trees from the robots' URDF, the reference for tests and benchmarks.
KDLREF_SRC := tools/kdlref/urdf_kdl.cpp
KDLREF_PKGS := orocos-kdl urdfdom
KDLREF_CFLAGS := $(shell pkg-config --cflags $(KDLREF_PKGS) 2>/dev/null) -Itools/kdlref
KDLREF_LIBS = $$(pkg-config --libs $(KDLREF_PKGS))

$(foreach v,$(VARIANTS),$(BUILD)/$(v)/tools/kdlref/%.o): HOST_CXXFLAGS += $(KDLREF_CFLAGS)
