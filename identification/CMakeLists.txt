nf_add_module(NAME identification DEPS nfdrive::core Ceres::ceres NLopt::nlopt)
