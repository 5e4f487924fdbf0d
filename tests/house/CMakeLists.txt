# The house rules (tests/house/check_house.py): file sizes, no tests/ includes in production
# code, a vendor-free transport API, no references to numbered sessions or issues.
add_test(NAME house.rules COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_house.py ${PROJECT_SOURCE_DIR})
set_tests_properties(house.rules PROPERTIES LABELS core TIMEOUT 60)
