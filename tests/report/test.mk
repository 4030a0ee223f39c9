# tests/report: the summary and report from LCM logs (tools/report/rig_summary.py, rig_report.py) on a synthetic
# log, also with hostile messages and damage added; the bounds check of their log reader (lcm_bounds.py); the fault
# sweep's judge (tests/hil/sweep_judge.py, tools/report/sweep_table.py) on a synthetic sweep.
TESTS += tests/report/test_lcm_bounds.py tests/report/test_rig_report.py tests/report/test_sweep_table.py
TEST_DEPS += $(LCMTYPES_PY)
