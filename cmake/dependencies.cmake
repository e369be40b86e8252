# The libraries every folder links: Debian's packages, and the two pinned wheels' libraries that
# scripts/setup.sh puts into the cache (ONNX Runtime for CLIP, MuJoCo for the DSO protocol). Each
# is found once here; the folders name what they link.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Qhull REQUIRED)
# CGAL (header-only here): the constrained Delaunay triangulation that caps a plane cut.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(yaml-cpp REQUIRED)
# valijson (header-only): the report's check of every item record against results/schema/.
find_package(valijson REQUIRED)
find_package(embree 3.13 REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake config of 2.4 names /usr/include/opencv4 in its
# include path, which does not exist unless OpenCV's headers are installed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
# nanoflann (header-only): the k-d tree of DSO's point-to-point ICP and sample distances.
pkg_check_modules(nanoflann REQUIRED IMPORTED_TARGET nanoflann>=1.4)

# Unicode (CLIP's text cleaning and pre-tokenisation) and zlib (its gzip-compressed vocabulary).
find_package(ICU REQUIRED COMPONENTS uc)
find_package(ZLIB REQUIRED)

# The setup script's cache, where the pinned wheels' libraries and headers are found.
if(DEFINED ENV{ATLAS_BENCH_CACHE})
  set(_atlas_cache $ENV{ATLAS_BENCH_CACHE})
else()
  set(_atlas_cache $ENV{HOME}/.cache/atlas-bench)
endif()

# ONNX Runtime's C++ API for the CLIP metric: the library of the pinned PyPI wheel and the headers
# of Debian trixie's libonnxruntime-dev of the same version, both put into the cache by
# scripts/setup_onnxruntime.sh. Without it the build goes on and the CLIP metric says "not built".
set(ATLAS_ORT_VERSION 1.21.0)
if(NOT ATLAS_ORT_ROOT)
  set(ATLAS_ORT_ROOT "${_atlas_cache}/onnxruntime-${ATLAS_ORT_VERSION}" CACHE PATH "ONNX Runtime (lib/, include/)")
endif()
set(ATLAS_ORT_LIBRARY ${ATLAS_ORT_ROOT}/lib/libonnxruntime.so.${ATLAS_ORT_VERSION})
if(EXISTS ${ATLAS_ORT_LIBRARY} AND EXISTS ${ATLAS_ORT_ROOT}/lib/libonnxruntime.so.1
   AND EXISTS ${ATLAS_ORT_ROOT}/include/onnxruntime_cxx_api.h)
  add_library(atlas_onnxruntime SHARED IMPORTED)
  set_target_properties(atlas_onnxruntime PROPERTIES IMPORTED_LOCATION ${ATLAS_ORT_LIBRARY}
                        IMPORTED_SONAME libonnxruntime.so.1
                        INTERFACE_INCLUDE_DIRECTORIES ${ATLAS_ORT_ROOT}/include)
  message(STATUS "ONNX Runtime ${ATLAS_ORT_VERSION}: ${ATLAS_ORT_LIBRARY}")
else()
  message(WARNING "ONNX Runtime ${ATLAS_ORT_VERSION} not found under '${ATLAS_ORT_ROOT}' (run scripts/setup.sh): "
                  "building without the CLIP metric")
endif()

# MuJoCo's C API for the DSO protocol, from the pinned PyPI wheel that scripts/setup.sh installs
# into the reference venv (the wheel ships include/mujoco/*.h and libmujoco.so.<version>).
set(ATLAS_MUJOCO_VERSION 4.1.0)
if(NOT ATLAS_MUJOCO_ROOT)
  file(GLOB _atlas_mujoco_dirs ${_atlas_cache}/venv-ref/lib/python3*/site-packages/mujoco)
  list(SORT _atlas_mujoco_dirs)
  if(_atlas_mujoco_dirs)
    list(GET _atlas_mujoco_dirs -1 _atlas_mujoco_dir)
  endif()
  set(ATLAS_MUJOCO_ROOT "${_atlas_mujoco_dir}" CACHE PATH "the mujoco wheel's package directory (include/, libmujoco.so.*)")
endif()
set(ATLAS_MUJOCO_LIBRARY ${ATLAS_MUJOCO_ROOT}/libmujoco.so.${ATLAS_MUJOCO_VERSION})
if(ATLAS_MUJOCO_ROOT AND EXISTS ${ATLAS_MUJOCO_LIBRARY} AND EXISTS ${ATLAS_MUJOCO_ROOT}/include/mujoco/mujoco.h)
  add_library(atlas_mujoco SHARED IMPORTED)
  set_target_properties(atlas_mujoco PROPERTIES IMPORTED_LOCATION ${ATLAS_MUJOCO_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${ATLAS_MUJOCO_ROOT}/include)
  message(STATUS "MuJoCo ${ATLAS_MUJOCO_VERSION}: ${ATLAS_MUJOCO_LIBRARY}")
else()
  message(WARNING "MuJoCo ${ATLAS_MUJOCO_VERSION} not found under '${ATLAS_MUJOCO_ROOT}' (run scripts/setup.sh): "
                  "building without it; the DSO protocol then needs --dso-engine native")
endif()

# The version header, rewritten at every build when the commit changes (cmake/write_version.cmake).
set(ATLAS_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/harness/run/version.h)
add_custom_target(atlas_version_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${ATLAS_VERSION_HEADER}
          -DPROJECT_VERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
  BYPRODUCTS ${ATLAS_VERSION_HEADER}
  COMMENT "version header")
