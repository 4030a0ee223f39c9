# tools/hil: the rig (docs/rig.md). Scenarios tests/hil/NAME.sh run in one QEMU guest (TCG,
# booted by virtme-ng from Debian's kernel), each on a fresh vcan0 logged by candump.
#   make hil            every scenario of HIL_SCENARIOS, one boot, into $(BUILD)/hil/
#   make hil-NAME       one scenario (any tests/hil/NAME.sh), into $(BUILD)/hil/
#   make hil-kernel     fetch the kernel into the cache (tools/hil/fetch-kernel.sh)
# A new scenario: write tests/hil/NAME.sh, add NAME to HIL_SCENARIOS (here or `HIL_SCENARIOS +=`
# in your component's .mk), and the binaries it runs to HIL_DEPS (`HIL_DEPS += $(JOINTSIM)` in
# your component's .mk; those are all included before this file and before tests/).
# make test runs them too (tests/hil/test_rig.sh), in the same single boot as the rig's self-tests.
# reach, silent_drive, malformed: issue 3's scenarios (a), (b), (c) on dual_arm_13 (tests/hil/rig_common.sh)
# lcm_TASK: issue 4's LCM scenarios, task generator -> gateway -> firmware (tests/hil/lcm_common.sh)
# image_*: the MCU image (QEMU build) as the firmware (tests/hil/image_common.sh): the rig runs it
# with --image
# fault_sweep: issue 11's fault sweep on the LCM chain (tests/hil/sweep_faults.sh, docs/firmware.md)
HIL_OWN := smoke reach silent_drive malformed lcm_carry lcm_pliers lcm_rudder lcm_wrench image_carry \
            image_watchdog fault_sweep
HIL_SCENARIOS := $(HIL_OWN) $(filter-out $(HIL_OWN),$(HIL_SCENARIOS))
HIL_DEPS += $(JOINTSIM) $(FW_POSIX) $(LINKSEND) $(BUSCHECK) $(GATEWAY) $(TASKGEN) $(LCMTYPES_PY) $(FW_QEMU_IMAGE).elf
HIL_RUN := tools/hil/run --image $(FW_QEMU_IMAGE).elf

.PHONY: hil hil-kernel
hil: $(HIL_DEPS) | $(DEPS_STAMP)
	$(HIL_RUN) --build $(BUILD) --out $(BUILD)/hil $(HIL_SCENARIOS)

hil-kernel:
	tools/hil/fetch-kernel.sh

hil-%: $(HIL_DEPS) | $(DEPS_STAMP)
	$(HIL_RUN) --build $(BUILD) --out $(BUILD)/hil $*
