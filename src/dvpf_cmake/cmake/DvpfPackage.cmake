# The DVPF package functions, in the spirit of ament_cmake_auto / drake_cc_library:
#
#   find_package(dvpf_cmake REQUIRED)               # flags + these functions
#   dvpf_find_package(dvpf_core)                    # find_package(... REQUIRED) + recorded
#   dvpf_find_package(PCL 1.10 COMPONENTS common)   #   as a dependency of the package Config
#   dvpf_add_library(dvpf_foo SOURCES src/foo.cpp PUBLIC dvpf_core::dvpf_core)
#   dvpf_add_executable(dvpf_foo_tool SOURCES src/main.cpp LIBS dvpf_foo)
#   dvpf_add_gtest(dvpf_foo_test SOURCES test/foo_test.cpp LIBS dvpf_foo)   # DvpfCommon.cmake
#   dvpf_package()                                  # last: install + Config from ONE list
#
# What a package gets without writing it:
# - every library: alias <project>::<export name>, project warning flags, include/ as its
#   public include directory, installed and exported in <project>Targets;
# - every installed executable: bin/ and the common install RPATH; its location in the
#   package Config as <executable>_EXECUTABLE (e.g. dvpf_planner_EXECUTABLE);
# - include/, config/ (as share/<project>/config, <project>_CONFIG_DIR in the Config) and
#   package.xml installed when they exist;
# - share/<project>/cmake/<project>Config.cmake with find_dependency() of every
#   dvpf_find_package() dependency (public and private: static libraries need both), and a
#   version file when the project has a version.
# Test-only dependencies (GTest, benchmark) use plain find_package(): they are not recorded.
include_guard(GLOBAL)
include(CMakePackageConfigHelpers)
set(_DVPF_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})

# dvpf_find_package(<name> <args...> [PRIVATE]): find_package(<name> <args...> REQUIRED),
# recorded for the package Config. PRIVATE: a dependency only of this package's SHARED
# libraries and executables, which consumers never see (not written to the Config). A macro so
# that the found package's variables (e.g. PCL_INCLUDE_DIRS) reach the caller.
macro(dvpf_find_package _dvpf_name)
  set(_dvpf_args ${ARGN})
  list(FIND _dvpf_args PRIVATE _dvpf_private)
  list(REMOVE_ITEM _dvpf_args PRIVATE)
  find_package(${_dvpf_name} ${_dvpf_args} REQUIRED)
  if(_dvpf_private EQUAL -1)
    string(REPLACE ";" " " _dvpf_dep "${_dvpf_name};${_dvpf_args}")
    set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY DVPF_DEPENDENCIES "${_dvpf_dep}")
  endif()
endmacro()

# dvpf_add_library(<name> [SHARED|STATIC|INTERFACE] [EXPORT_NAME <n>] [SOURCES ...]
#                  [PUBLIC ...] [PRIVATE ...] [SYSTEM_INCLUDES ...] [NO_INSTALL]
#                  [GENERATED])
# SHARED is the default. The alias is <project>::<export name> (default: the target name).
# GENERATED: code generated from IDL; built without the project warning flags.
# INTERFACE: header-only; no flags of its own (its consumers are project targets).
function(dvpf_add_library name)
  cmake_parse_arguments(ARG "SHARED;STATIC;INTERFACE;NO_INSTALL;GENERATED" "EXPORT_NAME"
                        "SOURCES;PUBLIC;PRIVATE;SYSTEM_INCLUDES" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "dvpf_add_library(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  set(_type SHARED)
  set(_scope PUBLIC)
  if(ARG_STATIC)
    set(_type STATIC)
  elseif(ARG_INTERFACE)
    set(_type INTERFACE)
    set(_scope INTERFACE)
  endif()
  if(NOT ARG_EXPORT_NAME)
    set(ARG_EXPORT_NAME ${name})
  endif()
  add_library(${name} ${_type} ${ARG_SOURCES})
  add_library(${PROJECT_NAME}::${ARG_EXPORT_NAME} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${ARG_EXPORT_NAME})
  if(_type STREQUAL "SHARED")
    # A shared library keeps the copy of the static dvpf_core it links to itself: without
    # this it re-exports every dvpf::core function, and an executable that links a stale
    # shared library beside a new libdvpf_core.a can bind to the library's old copy. Only
    # dvpf_core: it has no process-wide state. libdvpf_io.a stays exported on purpose: its log
    # level, log stream and stop signal must be one per process, which today only the dynamic
    # linker's binding to one exported copy gives (node_main in libdvpf_node.so sets them for
    # the code of every other library).
    target_link_options(${name} PRIVATE "LINKER:--exclude-libs,libdvpf_core.a")
  endif()
  # The project flags are build settings of compiled code; an INTERFACE (header-only) library
  # has none, its consumers' own flags apply.
  if(NOT ARG_GENERATED AND NOT ARG_INTERFACE)
    dvpf_project_target(${name})
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/include)
    target_include_directories(${name} ${_scope}
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  endif()
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${name} SYSTEM ${_scope} ${ARG_SYSTEM_INCLUDES})
  endif()
  target_compile_features(${name} ${_scope} cxx_std_20)
  if(ARG_PUBLIC)
    target_link_libraries(${name} ${_scope} ${ARG_PUBLIC})
  endif()
  if(ARG_PRIVATE)
    target_link_libraries(${name} PRIVATE ${ARG_PRIVATE})
  endif()
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${name} EXPORT ${PROJECT_NAME}Targets
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    set_property(DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY DVPF_HAS_EXPORTS TRUE)
  endif()
endfunction()

# dvpf_add_executable(<name> SOURCES ... [LIBS ...] [OUTPUT_NAME <n>] [DESTINATION <dir>]
#                     [DT_RPATH] [NO_INSTALL])
# Installed in bin/ by default (recorded in the Config as <output name>_EXECUTABLE).
# DT_RPATH writes DT_RPATH instead of DT_RUNPATH, which the loader also applies to the
# dependencies of the executable's libraries: needed where a library it loads was installed
# without an RPATH of its own (the vehicle link's vendor backends).
function(dvpf_add_executable name)
  cmake_parse_arguments(ARG "DT_RPATH;NO_INSTALL" "OUTPUT_NAME;DESTINATION" "SOURCES;LIBS"
                        ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "dvpf_add_executable(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  dvpf_project_target(${name})
  if(ARG_LIBS)
    target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  endif()
  set(_out ${name})
  if(ARG_OUTPUT_NAME)
    set_target_properties(${name} PROPERTIES OUTPUT_NAME ${ARG_OUTPUT_NAME})
    set(_out ${ARG_OUTPUT_NAME})
  endif()
  if(ARG_DT_RPATH)
    target_link_options(${name} PRIVATE -Wl,--disable-new-dtags)
  endif()
  if(NOT ARG_NO_INSTALL)
    if(NOT ARG_DESTINATION)
      set(ARG_DESTINATION ${CMAKE_INSTALL_BINDIR})
      set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY DVPF_EXECUTABLES ${_out})
    endif()
    # The package's own libraries relative to where the executable is installed (the common
    # $ORIGIN/../lib only fits bin/; a bench in lib/<package>/ needs $ORIGIN/..).
    file(RELATIVE_PATH _rel /prefix/${ARG_DESTINATION} /prefix/${CMAKE_INSTALL_LIBDIR})
    if(_rel STREQUAL "")
      set(_rel ".")
    endif()
    set_target_properties(${name} PROPERTIES INSTALL_RPATH "$ORIGIN/${_rel}")
    install(TARGETS ${name} RUNTIME DESTINATION ${ARG_DESTINATION})
  endif()
endfunction()

# dvpf_package(): the last call of a package's CMakeLists.txt.
function(dvpf_package)
  if(ARGN)
    message(FATAL_ERROR "dvpf_package(): takes no arguments (got ${ARGN})")
  endif()
  set(_share share/${PROJECT_NAME})
  set(_vars "")
  if(EXISTS ${PROJECT_SOURCE_DIR}/include)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/config)
    install(DIRECTORY config/ DESTINATION ${_share}/config)
    string(APPEND _vars "set(${PROJECT_NAME}_CONFIG_DIR \"\${PACKAGE_PREFIX_DIR}/${_share}/config\")\n")
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/package.xml)
    install(FILES package.xml DESTINATION ${_share})
  endif()
  get_property(_exes DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY DVPF_EXECUTABLES)
  foreach(_exe IN LISTS _exes)
    string(APPEND _vars
      "set(${_exe}_EXECUTABLE \"\${PACKAGE_PREFIX_DIR}/${CMAKE_INSTALL_BINDIR}/${_exe}\")\n")
  endforeach()
  set(_deps "")
  get_property(_found DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY DVPF_DEPENDENCIES)
  foreach(_dep IN LISTS _found)
    string(APPEND _deps "find_dependency(${_dep})\n")
  endforeach()
  set(_targets "")
  get_property(_has_exports DIRECTORY ${PROJECT_SOURCE_DIR} PROPERTY DVPF_HAS_EXPORTS)
  if(_has_exports)
    install(EXPORT ${PROJECT_NAME}Targets NAMESPACE ${PROJECT_NAME}::
      DESTINATION ${_share}/cmake)
    set(_targets "include(\"\${CMAKE_CURRENT_LIST_DIR}/${PROJECT_NAME}Targets.cmake\")")
  endif()
  set(DVPF_CONFIG_VARIABLES "${_vars}")
  set(DVPF_CONFIG_DEPENDENCIES "${_deps}")
  set(DVPF_CONFIG_TARGETS "${_targets}")
  configure_package_config_file(${_DVPF_CMAKE_DIR}/DvpfPackageConfig.cmake.in
    ${PROJECT_BINARY_DIR}/${PROJECT_NAME}Config.cmake INSTALL_DESTINATION ${_share}/cmake)
  set(_files ${PROJECT_BINARY_DIR}/${PROJECT_NAME}Config.cmake)
  if(PROJECT_VERSION)
    write_basic_package_version_file(${PROJECT_BINARY_DIR}/${PROJECT_NAME}ConfigVersion.cmake
      VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
    list(APPEND _files ${PROJECT_BINARY_DIR}/${PROJECT_NAME}ConfigVersion.cmake)
  endif()
  install(FILES ${_files} DESTINATION ${_share}/cmake)
endfunction()
