# Installing egopose as a library: egopose.h, libegopose (shared, with SOVERSION, and static),
# egoposeConfig.cmake + egoposeConfigVersion.cmake (target egopose::egopose, the shared library;
# egopose::egopose_static) and egopose.pc; apps/egopose installs the CLI beside them. Through
# add_subdirectory the same egopose::egopose target exists. Consumers get the include directory
# and nothing else: no warning flags, no Eigen, no private dependency.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(EGP_PACKAGE_DIR ${CMAKE_CURRENT_LIST_DIR})
set(EGP_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/egopose)

set_target_properties(egopose_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      EXPORT_NAME egopose)
target_include_directories(egopose_shared INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/platform>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
add_library(egopose::egopose ALIAS egopose_shared)

# libegopose.a: the C API and every static library below it merged into one archive, so a
# consumer links one file plus the system libraries XNNPACK needs (EGP_STATIC_SYSTEM_LIBS).
set(EGP_STATIC_PARTS egp_capi egp_engine egp_tracking egp_pre egp_post egp_runtime egp_kernels egp_base)
set(EGP_STATIC_SYSTEM_LIBS XNNPACK pthreadpool cpuinfo)
set(EGP_STATIC_ARCHIVE ${PROJECT_BINARY_DIR}/lib/${CMAKE_STATIC_LIBRARY_PREFIX}egopose${CMAKE_STATIC_LIBRARY_SUFFIX})
if(NOT MSVC)
  set(script "CREATE ${EGP_STATIC_ARCHIVE}\n")
  foreach(part IN LISTS EGP_STATIC_PARTS)
    string(APPEND script "ADDLIB $<TARGET_FILE:${part}>\n")
  endforeach()
  string(APPEND script "SAVE\nEND\n")
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/egopose_static.mri CONTENT "${script}")
  set(parts_files "")
  foreach(part IN LISTS EGP_STATIC_PARTS)
    list(APPEND parts_files $<TARGET_FILE:${part}>)
  endforeach()
  add_custom_command(OUTPUT ${EGP_STATIC_ARCHIVE}
                     COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/lib
                     COMMAND ${CMAKE_COMMAND} -E rm -f ${EGP_STATIC_ARCHIVE}
                     COMMAND ${CMAKE_AR} -M < ${PROJECT_BINARY_DIR}/egopose_static.mri
                     DEPENDS ${EGP_STATIC_PARTS} ${parts_files}
                     COMMENT "Merging the static libraries into libegopose.a")
  add_custom_target(egopose_static_archive ALL DEPENDS ${EGP_STATIC_ARCHIVE})
  install(FILES ${EGP_STATIC_ARCHIVE} DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

install(TARGETS egopose_shared EXPORT egoposeTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/platform/egopose.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT egoposeTargets NAMESPACE egopose:: DESTINATION ${EGP_CMAKE_INSTALL_DIR})

configure_package_config_file(${EGP_PACKAGE_DIR}/egoposeConfig.cmake.in ${PROJECT_BINARY_DIR}/egoposeConfig.cmake
                              INSTALL_DESTINATION ${EGP_CMAKE_INSTALL_DIR})
# The C ABI keeps working within a major version (structs only grow, see egopose.h).
write_basic_package_version_file(${PROJECT_BINARY_DIR}/egoposeConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/egoposeConfig.cmake ${PROJECT_BINARY_DIR}/egoposeConfigVersion.cmake
        DESTINATION ${EGP_CMAKE_INSTALL_DIR})

list(TRANSFORM EGP_STATIC_SYSTEM_LIBS PREPEND "-l" OUTPUT_VARIABLE EGP_PC_PRIVATE_LIBS)
list(JOIN EGP_PC_PRIVATE_LIBS " " EGP_PC_PRIVATE_LIBS)
configure_file(${EGP_PACKAGE_DIR}/egopose.pc.in ${PROJECT_BINARY_DIR}/egopose.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/egopose.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
