# tools/spy: make spy (lcm-spy with the project's types, tools/spy/spy.sh) and the LCM log checker
# kinsync.tools.LogCheck (tools/spy/logcheck.sh --log FILE), both on the jar of lcmtypes.mk.
#   $(LOGCHECK_JAR)   the checker's classes; run it with tools/spy/logcheck.sh (docs/lcm.md)
LOGCHECK_JAR := $(BUILD)/spy/kinsync_logcheck.jar

$(LOGCHECK_JAR): tools/spy/LogCheck.java $(LCMTYPES_JAR)
	@rm -rf $(@D)/classes && mkdir -p $(@D)/classes
	javac -Xlint:all -Werror -cp $(LCM_JAR):$(LCMTYPES_JAR) -d $(@D)/classes $<
	jar cf $@ -C $(@D)/classes .

ALL_TARGETS += $(LOGCHECK_JAR)
.PHONY: spy logcheck
logcheck: $(LOGCHECK_JAR)
spy: $(LCMTYPES_JAR)
	BUILD=$(BUILD) tools/spy/spy.sh
