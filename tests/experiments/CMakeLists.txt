nf_add_test_suite(NAME experiments DEPS nfdrive::experiments)
