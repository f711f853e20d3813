nf_add_test_suite(NAME identification DEPS nfdrive::identification)
