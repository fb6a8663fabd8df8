# Browser test of the HTML replay viewer (headless Chromium); skipped when Chromium is missing.
add_test(NAME viewer.browser
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:endure_cli> ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(viewer.browser PROPERTIES LABELS viewer SKIP_RETURN_CODE 77 TIMEOUT 180)
