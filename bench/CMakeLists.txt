add_executable(tandem_bench bench_kinematics.cpp bench_cell.cpp bench_walkthrough.cpp
                            bench_oscillation.cpp bench_scheduling.cpp
                            bench_prediction.cpp)
target_compile_options(tandem_bench PRIVATE ${TANDEM_WARNINGS})
target_link_libraries(tandem_bench PRIVATE tandem_sim tandem_interaction tandem_scheduling tandem_prediction benchmark::benchmark_main)
