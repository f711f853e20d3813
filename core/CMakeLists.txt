nf_add_module(NAME core DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(nfdrive_core PRIVATE NFDRIVE_VERSION="${PROJECT_VERSION}")

# The git commit recorded in every run's manifest, refreshed at every build (cmake/GitCommit.cmake).
set(_commit_header "${CMAKE_CURRENT_BINARY_DIR}/generated/nf_git_commit.h")
add_custom_target(nfdrive_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${_commit_header}
                          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
                  BYPRODUCTS ${_commit_header}
                  COMMENT "" VERBATIM)
add_dependencies(nfdrive_core nfdrive_git_commit)
target_include_directories(nfdrive_core PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
# Internal headers (the model's state and its kernels) are included from src/ as "kernels/x.h".
target_include_directories(nfdrive_core PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
