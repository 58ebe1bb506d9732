# The browser check of report.html: headless Chromium through chromedriver
# (Debian 12's chromium, chromium-driver, python3-selenium, python3-pil; see
# scripts/setup-debian.sh). Registered whatever is installed, so that a
# machine without them fails the check rather than skipping it.
add_test(NAME browser.report_html
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/check_report_html.py"
          $<TARGET_FILE:glassgrind> "${CMAKE_CURRENT_BINARY_DIR}/scratch")
set_tests_properties(browser.report_html PROPERTIES LABELS browser TIMEOUT 120)
