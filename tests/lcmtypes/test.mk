# tests/lcmtypes: the lcm-spy check. Python lcm writes a log of every kinsync type, Java decodes it with
# the generated classes of the jar lcm-spy loads (DecodeTest.java, values from Expected.java), and the
# log checker of tools/spy is tested on good and broken logs; test_schema.py: what lcmtypes/lcm_schema.py refuses.
# test_decode.py finds BUILD in the environment.
LCMTEST_CLASSES := $(BUILD)/tests/lcmtypes/classes/.stamp

$(LCMTEST_CLASSES): tests/lcmtypes/DecodeTest.java tests/lcmtypes/Expected.java $(LCMTYPES_JAR)
	@rm -rf $(@D) && mkdir -p $(@D)
	javac -Xlint:all -Werror -cp $(LCM_JAR):$(LCMTYPES_JAR) -d $(@D) $(filter %.java,$^)
	@touch $@

export BUILD
TESTS += tests/lcmtypes/test_decode.py tests/lcmtypes/test_schema.py
TEST_DEPS += $(LCMTEST_CLASSES) $(LCMTYPES_PY) $(LOGCHECK_JAR) $(LCMREC)

.PHONY: test-lcmtypes
test-lcmtypes: $(LCMTEST_CLASSES) $(LCMTYPES_PY) $(LOGCHECK_JAR) $(LCMREC)
	tests/run-all.sh tests/lcmtypes/test_decode.py tests/lcmtypes/test_schema.py
