# Independent maths: includes nothing from core/ (checked at build time).
# NLopt (libnlopt-cxx-dev: nlopt.hpp over the C library of libnlopt-dev):
# bound-constrained L-BFGS for the likelihood, BOBYQA for the infill.
find_package(NLopt 2.7 REQUIRED)
fowtccd_add_layer(surrogate DIR surrogate SOURCES
  expected_improvement.cc kriging.cc multistart.cc rbf_interpolator.cc sobol.cc)
target_link_libraries(fowtccd_surrogate PUBLIC Eigen3::Eigen PRIVATE ${NLOPT_LIBRARIES})
