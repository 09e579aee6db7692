# The case scripts: RunFunctions (runApplication, getApplication), CleanFunctions, listTimes.
add_test(NAME scripts_CaseScripts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/CaseScriptsTest.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/test/scratch/scripts)
set_tests_properties(scripts_CaseScripts PROPERTIES LABELS unit TIMEOUT 120)
