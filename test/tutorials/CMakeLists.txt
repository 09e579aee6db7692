# Tutorials' own scripts, tested on synthetic cases (the tutorials' runs are in test/cases).
# The MARIN record is kept outside the project, in ../shared/validation of its root (one
# level further up for a checkout in a folder of worktrees); the test also checks how the
# record file parses when it finds it, and says it skips that check when it does not.
find_file(PCISPH_MARIN_RECORD spheric-test2-marin-record-part.csv
  PATHS ${PROJECT_SOURCE_DIR}/../shared/validation ${PROJECT_SOURCE_DIR}/../../shared/validation
  NO_DEFAULT_PATH NO_CACHE)
set(recordEnv "")
if(PCISPH_MARIN_RECORD)
  set(recordEnv "PCISPH_MARIN_RECORD=${PCISPH_MARIN_RECORD}")
endif()

add_test(NAME tutorial_damBreak3DReport COMMAND /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/damBreak3DReportTest.py)
set_tests_properties(tutorial_damBreak3DReport PROPERTIES LABELS unit TIMEOUT 120
  ENVIRONMENT "PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR};${recordEnv}")

# The column tutorial's report on synthetic runs of known error (Martin & Moyce's own curves,
# run early by the gate correction, scaled); each run draws its figure, so integration.
add_test(NAME tutorial_damBreakColumn2DReport COMMAND /usr/bin/python3
  ${CMAKE_CURRENT_SOURCE_DIR}/damBreakColumn2DReportTest.py)
set_tests_properties(tutorial_damBreakColumn2DReport PROPERTIES LABELS integration TIMEOUT 120
  ENVIRONMENT "PCISPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
