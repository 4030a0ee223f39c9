# tests/report: the summary and report from LCM logs (tools/report/rig_summary.py, rig_report.py) on a synthetic log.
TESTS += tests/report/test_rig_report.py
TEST_DEPS += $(LCMTYPES_PY)
