# The case scripts: RunFunctions (runApplication, getApplication), CleanFunctions, listTimes.
add_test(NAME scriptsRunCleanListTimes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scriptsTest.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test/scratch/scripts)
set_tests_properties(scriptsRunCleanListTimes PROPERTIES LABELS "unit;scripts" TIMEOUT 120)
