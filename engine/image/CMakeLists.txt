# Images: OpenImageIO in a module loaded on first use (oiio_module.cpp says why), files written
# whole and read back as 8-bit RGB, and images laid out on a grid (contact sheets).
atlas_library(atlas_image oiio_library.cpp write_image.cpp contact_sheet.cpp)
target_link_libraries(atlas_image PUBLIC atlas_io PRIVATE ${CMAKE_DL_LIBS})
add_library(atlas_oiio MODULE oiio_module.cpp)
target_include_directories(atlas_oiio PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(atlas_oiio PRIVATE PkgConfig::OpenImageIO)
target_compile_options(atlas_oiio PRIVATE -Wall -Wextra)
add_dependencies(atlas_image atlas_oiio)
target_compile_definitions(atlas_image PRIVATE ATLAS_OIIO_MODULE_PATH="$<TARGET_FILE:atlas_oiio>")
