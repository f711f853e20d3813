nf_add_module(NAME control DEPS nfdrive::core nfdrive::identification)
