add_library(fowtccd_surrogate rbf_interpolator.cc)
target_link_libraries(fowtccd_surrogate PUBLIC Eigen3::Eigen)
target_include_directories(fowtccd_surrogate PUBLIC ${PROJECT_SOURCE_DIR})
