# benchmarks are added in bench/*.c
# They print figures only and are not ctest tests; run them by hand (docs/performance.md).

# bench_neck: passive neck chain and NBDL scenario timings (docs/performance.md).
# --wrap counts the allocation calls of liboccusim's C code; without sanitizers the bench also
# interposes malloc/calloc/realloc to count every call in the process (ASan has its own).
add_executable(bench_neck bench_neck.c)
target_include_directories(bench_neck PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(bench_neck PRIVATE OCC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(NOT OCC_SANITIZE)
  target_compile_definitions(bench_neck PRIVATE OCC_BENCH_INTERPOSE)
endif()
target_link_options(bench_neck PRIVATE "LINKER:--wrap=malloc,--wrap=calloc,--wrap=realloc")
target_link_libraries(bench_neck PRIVATE occusim)

# bench_muscle: ns per occ_muscle_rigid, occ_curve_eval (table and exact), compliant evaluation
# and step over the 72 Mortensen muscles (docs/muscles.md 1.1).
add_executable(bench_muscle bench_muscle.c)
target_include_directories(bench_muscle PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(bench_muscle PRIVATE OCC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(bench_muscle PRIVATE occusim)

# bench_muscles: the neck with its muscles under the MuJoCo peer's protocol and PD controller.
add_executable(bench_muscles bench_muscles.c)
target_include_directories(bench_muscles PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(bench_muscles PRIVATE OCC_SOURCE_DIR="${CMAKE_SOURCE_DIR}" _DEFAULT_SOURCE)
target_link_libraries(bench_muscles PRIVATE occusim)

# bench_rating: milliseconds per ISO/TS 18571 rating of two 3000-sample curves.
add_executable(bench_rating bench_rating.c)
target_include_directories(bench_rating PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(bench_rating PRIVATE occusim)

# bench_active_neck: the active neck (72 muscles, Happee VCR + CCR): us per step, real-time factor,
# split into controllers, sensors, muscles and ODE, and step convergence (docs/performance.md).
add_executable(bench_active_neck bench_active_neck.c)
target_include_directories(bench_active_neck PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(bench_active_neck PRIVATE OCC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(bench_active_neck PRIVATE occusim)

# bench_batch: cases per second of occusim batch (200 NBDL happee cases) on 1 and 2 workers.
add_executable(bench_batch bench_batch.c)
target_include_directories(bench_batch PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(bench_batch PRIVATE OCC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(bench_batch PRIVATE occusim)

# bench_seat: passive full occupant on the compliant car seat with contact: us per step, real-time
# factor, split into ODE, collision, contact forces and passive laws; 1 ms vs 0.5 ms convergence.
add_executable(bench_seat bench_seat.c)
target_include_directories(bench_seat PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
target_compile_definitions(bench_seat PRIVATE OCC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(bench_seat PRIVATE occusim)
