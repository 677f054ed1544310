aerohopf_test(test_core_case_file unit test_case_file.cpp)
aerohopf_test(test_core_resources unit test_resources.cpp)
