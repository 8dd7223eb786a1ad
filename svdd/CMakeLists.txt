# One-class boundaries (SVDD paper, sections 3.2-3.3): feature scaling, the libsvm one-class model in the
# paper's SVDD form, the precomputed decision table, the cross-validated (gamma, nu) choice and the boundary
# store. libsvm stays private: no public header exposes svm.h.
find_package(Threads REQUIRED)
tread_module(svdd DEPS tread::core Eigen3::Eigen
  PRIVATE_DEPS tread_libsvm tread::io tread::yaml yaml-cpp ZLIB::ZLIB Threads::Threads tread_opencv)
# The manifest records which tread wrote a boundary.
target_compile_definitions(tread_svdd PRIVATE TREAD_VERSION="${PROJECT_VERSION}")
