cmake_minimum_required(VERSION 3.20)
project(occusim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O2 -g")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

option(OCC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(OCC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(ASSIMP REQUIRED IMPORTED_TARGET assimp)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
pkg_check_modules(MPI REQUIRED IMPORTED_TARGET mpi-c)

# Library modules (one folder each); a module joins the build when it is listed here.
set(OCC_MODULES analysis batch belt contact control math model muscle neuro physics record report scenario util)
set(OCC_C_SOURCES)
foreach(module ${OCC_MODULES})
  file(GLOB module_sources CONFIGURE_DEPENDS src/${module}/*.c src/${module}/*.cpp)
  list(APPEND OCC_C_SOURCES ${module_sources})
endforeach()
add_library(occusim STATIC ${OCC_C_SOURCES})
# The joint-space solve's short dense loops (factorisation, rank-one updates) vectorise at -O3;
# without -ffast-math that keeps every result bit-identical (docs/performance.md).
set_source_files_properties(src/physics/damping.c src/physics/muscle_damping.c PROPERTIES COMPILE_OPTIONS "-O3")
target_include_directories(occusim PUBLIC include PRIVATE src)
target_compile_definitions(occusim PRIVATE dDOUBLE OCC_VERSION="${PROJECT_VERSION}")
target_link_libraries(occusim PUBLIC PkgConfig::ODE PkgConfig::URDFDOM PkgConfig::ASSIMP
                      PkgConfig::YAML PkgConfig::TINYXML PkgConfig::FFTW PkgConfig::NLOPT PkgConfig::PLPLOT
                      PkgConfig::BULLET PkgConfig::HDF5 PkgConfig::MPI m)

# The command's files; a subcommand joins when it is listed here.
set(OCC_CLI_SOURCES src/cli/main.c src/cli/commands.c src/cli/cmd_rate.c src/cli/cmd_validate.c
                    src/cli/cmd_plot.c src/cli/cmd_tf.c src/cli/cmd_comfort.c
                    src/cli/cmd_batch.c src/cli/cmd_fit.c src/cli/cmd_falling_head.c)
add_executable(occusim_cli ${OCC_CLI_SOURCES})
set_target_properties(occusim_cli PROPERTIES OUTPUT_NAME occusim)
target_include_directories(occusim_cli PRIVATE src)
target_compile_definitions(occusim_cli PRIVATE OCC_VERSION="${PROJECT_VERSION}")
target_link_libraries(occusim_cli PRIVATE occusim)

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
