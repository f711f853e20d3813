nf_add_test_suite(NAME control DEPS nfdrive::control nfdrive::experiments)
