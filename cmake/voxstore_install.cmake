# The installable package: the libraries behind the public API (include/voxstore/), their CMake
# package (voxstoreConfig.cmake, targets voxstore::voxstore_*), voxstore.pc, the `voxstore` binary,
# and a Debian package of all of it (cpack -G DEB). Internal headers are not installed.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# voxstore::voxstore: everything the public API needs, for users who do not pick libraries.
add_library(voxstore_api INTERFACE)
set_target_properties(voxstore_api PROPERTIES EXPORT_NAME voxstore)
target_link_libraries(voxstore_api INTERFACE voxstore_query voxstore_render)

set(voxstore_api_libraries voxstore_query voxstore_render voxstore_index voxstore_storage voxstore_base)
install(TARGETS ${voxstore_api_libraries} voxstore_api EXPORT voxstoreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/voxstore DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS voxstore RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(voxstore_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/voxstore)
install(EXPORT voxstoreTargets NAMESPACE voxstore:: DESTINATION ${voxstore_cmake_dir})
configure_package_config_file(cmake/voxstoreConfig.cmake.in voxstoreConfig.cmake
  INSTALL_DESTINATION ${voxstore_cmake_dir})
write_basic_package_version_file(voxstoreConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/voxstoreConfig.cmake ${PROJECT_BINARY_DIR}/voxstoreConfigVersion.cmake
  DESTINATION ${voxstore_cmake_dir})

# voxstore.pc: the static libraries need their dependencies at link time, so they are in Requires/Libs.
set(VOXSTORE_PC_REQUIRES "libzstd libxxhash zlib libpng OpenEXR")
set(VOXSTORE_PC_LIBS "-lboost_iostreams -pthread")
if(VOXSTORE_HAVE_HDF5)
  string(APPEND VOXSTORE_PC_REQUIRES " hdf5")
endif()
if(VOXSTORE_HAVE_TIFF)
  string(APPEND VOXSTORE_PC_REQUIRES " libtiff-4")
endif()
if(VOXSTORE_HAVE_NIFTI)
  string(APPEND VOXSTORE_PC_LIBS " -lnifti2 -lznz -lm")
endif()
if(VOXSTORE_HAVE_GDCM)
  string(APPEND VOXSTORE_PC_LIBS " -lgdcmMSFF -lgdcmDSED -lgdcmCommon -lgdcmDICT -lgdcmIOD")
endif()
# Relocatable: the prefix is found from where the .pc file lies (cmake --install --prefix, cpack).
file(RELATIVE_PATH VOXSTORE_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" VOXSTORE_PC_TO_PREFIX "${VOXSTORE_PC_TO_PREFIX}")
configure_file(cmake/voxstore.pc.in voxstore.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/voxstore.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# cpack -G DEB (in the build directory): Depends is computed by dpkg-shlibdeps from the binary.
set(CPACK_PACKAGE_NAME voxstore)
set(CPACK_PACKAGE_CONTACT "voxstore maintainers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Out-of-core storage engine for volumetric data: isosurface queries and rendering")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
find_program(VOXSTORE_DPKG_SHLIBDEPS dpkg-shlibdeps)
if(VOXSTORE_DPKG_SHLIBDEPS)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
endif()
include(CPack)
