nf_add_module(NAME core DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(nfdrive_core PRIVATE NFDRIVE_VERSION="${PROJECT_VERSION}"
                                                NFDRIVE_GIT_COMMIT="${NFDRIVE_GIT_COMMIT}")
