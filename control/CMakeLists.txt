nf_add_module(NAME control DEPS nfdrive::core nfdrive::identification)

# glibc's vector math library (libmvec, part of libc6) for the references' sines (reference.cc).
find_library(NFDRIVE_LIBMVEC NAMES mvec)
if(NFDRIVE_LIBMVEC AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_compile_definitions(nfdrive_control PRIVATE NFDRIVE_HAVE_LIBMVEC)
  target_link_libraries(nfdrive_control PUBLIC ${NFDRIVE_LIBMVEC})
endif()
