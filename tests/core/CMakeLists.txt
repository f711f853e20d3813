nf_add_test_suite(NAME core DEPS nfdrive::core $<$<TARGET_EXISTS:Fuzzylite::fuzzylite>:Fuzzylite::fuzzylite>)
