# Independent maths: includes nothing from core/ (checked at build time).
fowtccd_add_layer(surrogate DIR surrogate SOURCES rbf_interpolator.cc)
target_link_libraries(fowtccd_surrogate PUBLIC Eigen3::Eigen)
