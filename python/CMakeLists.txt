# The Python extension _atlas_bench (nanobind) of the atlas_bench package: the harness's work items
# (place, evaluate, replay, refine, render, the store, run) and the Atlas3D losses, numpy arrays
# and JSON text across the boundary (docs/python.md). pyproject.toml builds it with
# ATLAS_BUILD_PYTHON=ON; the package's Python modules are in atlas_bench/.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                OUTPUT_VARIABLE _atlas_nanobind_dir RESULT_VARIABLE _atlas_nanobind_found)
if(NOT _atlas_nanobind_found EQUAL 0)
  message(FATAL_ERROR "ATLAS_BUILD_PYTHON: ${Python_EXECUTABLE} has no nanobind (pip install nanobind, or "
                      "pip install . which brings it)")
endif()
find_package(nanobind CONFIG REQUIRED PATHS "${_atlas_nanobind_dir}" NO_DEFAULT_PATH)

nanobind_add_module(atlas_python NB_STATIC
  module.cpp engine_call.cpp json_arguments.cpp mesh_arrays.cpp bind_mesh.cpp bind_evaluate.cpp bind_losses.cpp
  bind_refine.cpp bind_render.cpp bind_store.cpp)
set_target_properties(atlas_python PROPERTIES OUTPUT_NAME _atlas_bench)
target_include_directories(atlas_python PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_options(atlas_python PRIVATE -Wall -Wextra)
target_link_libraries(atlas_python PRIVATE atlas_run atlas_reports atlas_render)
# The archives' symbols stay inside the module: it exports its init function only, so it cannot
# clash with another extension's copy of the same library (Eigen, nlohmann-json, Embree's users).
target_link_options(atlas_python PRIVATE -Wl,--exclude-libs,ALL)

# Installed into the package: the module, and OpenImageIO's module beside it (the package points
# ATLAS_OIIO_MODULE at it on import). MuJoCo and ONNX Runtime stay where scripts/setup.sh put them;
# the module finds them by the absolute run path below.
set(_atlas_rpath "$ORIGIN")
foreach(_lib atlas_mujoco atlas_onnxruntime)
  if(TARGET ${_lib})
    get_target_property(_location ${_lib} IMPORTED_LOCATION)
    get_filename_component(_dir "${_location}" DIRECTORY)
    list(APPEND _atlas_rpath "${_dir}")
  endif()
endforeach()
set_target_properties(atlas_python PROPERTIES INSTALL_RPATH "${_atlas_rpath}")
install(TARGETS atlas_python LIBRARY DESTINATION atlas_bench COMPONENT python)
install(TARGETS atlas_oiio LIBRARY DESTINATION atlas_bench COMPONENT python)
