# Sources of voxstore_storage in storage/sources (target_sources(voxstore_storage PRIVATE ...)).
target_sources(voxstore_storage PRIVATE
  borrowed_source.cc
  data_stream.cc
  header_text.cc
  inflate_decoder.cc
  metaimage_source.cc
  nrrd_source.cc
  number_pattern.cc
  open_volume_source.cc
  raw_source.cc
  rescaled_source.cc
  slice_stack_source.cc
  stream_volume_source.cc
  time_series.cc
  zstd_decoder.cc
)

# Optional formats read with Debian's libraries (scripts/install_deps.sh installs them). Each is on
# by default and left out with a warning when its library is missing; VOXSTORE_HAVE_<FORMAT> (a
# definition of open_volume_source.cc, and a cache variable for tests/) says which ones were built.
option(VOXSTORE_WITH_NIFTI "Read NIfTI-1/NIfTI-2 volumes with libnifti2 (libnifti2-dev)" ON)

set(VOXSTORE_HAVE_NIFTI OFF CACHE INTERNAL "")
if(VOXSTORE_WITH_NIFTI)
  # Found by hand: Debian 12's NIFTIConfig.cmake names library paths that the package does not ship.
  find_path(VOXSTORE_NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
  find_library(VOXSTORE_NIFTI2_LIBRARY nifti2)
  find_library(VOXSTORE_ZNZ_LIBRARY znz)
  if(VOXSTORE_NIFTI_INCLUDE_DIR AND VOXSTORE_NIFTI2_LIBRARY AND VOXSTORE_ZNZ_LIBRARY)
    target_sources(voxstore_storage PRIVATE nifti_source.cc)
    set_property(SOURCE nifti_source.cc TARGET_DIRECTORY voxstore_storage APPEND PROPERTY
      INCLUDE_DIRECTORIES "${VOXSTORE_NIFTI_INCLUDE_DIR}")
    target_link_libraries(voxstore_storage PRIVATE ${VOXSTORE_NIFTI2_LIBRARY} ${VOXSTORE_ZNZ_LIBRARY} ZLIB::ZLIB m)
    set_property(SOURCE open_volume_source.cc TARGET_DIRECTORY voxstore_storage APPEND PROPERTY
      COMPILE_DEFINITIONS VOXSTORE_HAVE_NIFTI=1)
    set(VOXSTORE_HAVE_NIFTI ON CACHE INTERNAL "")
  else()
    message(WARNING "libnifti2 not found: NIfTI input is left out (install libnifti2-dev, or -DVOXSTORE_WITH_NIFTI=OFF)")
  endif()
endif()

option(VOXSTORE_WITH_HDF5 "Read HDF5 datasets with libhdf5 (libhdf5-dev)" ON)
set(VOXSTORE_HAVE_HDF5 OFF CACHE INTERNAL "")
if(VOXSTORE_WITH_HDF5)
  pkg_check_modules(VOXSTORE_HDF5 QUIET IMPORTED_TARGET hdf5)
  if(VOXSTORE_HDF5_FOUND)
    target_sources(voxstore_storage PRIVATE hdf5_source.cc)
    target_link_libraries(voxstore_storage PRIVATE PkgConfig::VOXSTORE_HDF5)
    set_property(SOURCE open_volume_source.cc TARGET_DIRECTORY voxstore_storage APPEND PROPERTY
      COMPILE_DEFINITIONS VOXSTORE_HAVE_HDF5=1)
    set(VOXSTORE_HAVE_HDF5 ON CACHE INTERNAL "")
  else()
    message(WARNING "libhdf5 not found: HDF5 input is left out (install libhdf5-dev, or -DVOXSTORE_WITH_HDF5=OFF)")
  endif()
endif()

option(VOXSTORE_WITH_TIFF "Read TIFF/BigTIFF stacks with libtiff (libtiff-dev)" ON)
set(VOXSTORE_HAVE_TIFF OFF CACHE INTERNAL "")
if(VOXSTORE_WITH_TIFF)
  pkg_check_modules(VOXSTORE_TIFF QUIET IMPORTED_TARGET libtiff-4>=4.5)
  if(VOXSTORE_TIFF_FOUND)
    target_sources(voxstore_storage PRIVATE tiff_source.cc)
    target_link_libraries(voxstore_storage PRIVATE PkgConfig::VOXSTORE_TIFF)
    set_property(SOURCE open_volume_source.cc TARGET_DIRECTORY voxstore_storage APPEND PROPERTY
      COMPILE_DEFINITIONS VOXSTORE_HAVE_TIFF=1)
    set(VOXSTORE_HAVE_TIFF ON CACHE INTERNAL "")
  else()
    message(WARNING "libtiff >= 4.5 not found: TIFF input is left out (install libtiff-dev, or -DVOXSTORE_WITH_TIFF=OFF)")
  endif()
endif()

option(VOXSTORE_WITH_GDCM "Read DICOM series with GDCM (libgdcm-dev)" ON)
set(VOXSTORE_HAVE_GDCM OFF CACHE INTERNAL "")
if(VOXSTORE_WITH_GDCM)
  # Found by hand: GDCMConfig.cmake pulls in VTK and Python targets that voxstore does not need.
  find_path(VOXSTORE_GDCM_INCLUDE_DIR gdcmImageReader.h PATH_SUFFIXES gdcm-3.0 gdcm-3.1 gdcm)
  set(VOXSTORE_GDCM_LIBRARIES "")
  foreach(lib gdcmMSFF gdcmDSED gdcmCommon gdcmDICT gdcmIOD)
    find_library(VOXSTORE_GDCM_${lib} ${lib})
    if(VOXSTORE_GDCM_${lib})
      list(APPEND VOXSTORE_GDCM_LIBRARIES ${VOXSTORE_GDCM_${lib}})
    endif()
  endforeach()
  list(LENGTH VOXSTORE_GDCM_LIBRARIES gdcm_found)
  if(VOXSTORE_GDCM_INCLUDE_DIR AND gdcm_found EQUAL 5)
    target_sources(voxstore_storage PRIVATE dicom_series_source.cc)
    # -isystem: GDCM's headers trip clang's -Wdeprecated-copy, which -Werror must not apply to.
    set_property(SOURCE dicom_series_source.cc TARGET_DIRECTORY voxstore_storage APPEND PROPERTY
      COMPILE_OPTIONS "-isystem${VOXSTORE_GDCM_INCLUDE_DIR}")
    target_link_libraries(voxstore_storage PRIVATE ${VOXSTORE_GDCM_LIBRARIES})
    set_property(SOURCE open_volume_source.cc TARGET_DIRECTORY voxstore_storage APPEND PROPERTY
      COMPILE_DEFINITIONS VOXSTORE_HAVE_GDCM=1)
    set(VOXSTORE_HAVE_GDCM ON CACHE INTERNAL "")
  else()
    message(WARNING "GDCM not found: DICOM input is left out (install libgdcm-dev, or -DVOXSTORE_WITH_GDCM=OFF)")
  endif()
endif()
