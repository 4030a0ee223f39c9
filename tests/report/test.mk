# tests/report: the summary and report from LCM logs (tools/report/rig_summary.py, rig_report.py) on a synthetic
# log, also with hostile messages and damage added; the bounds check of their log reader (lcm_bounds.py).
TESTS += tests/report/test_lcm_bounds.py tests/report/test_rig_report.py
TEST_DEPS += $(LCMTYPES_PY)
