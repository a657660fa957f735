add_executable(tandem_bench bench_kinematics.cpp bench_cell.cpp bench_walkthrough.cpp
                            bench_oscillation.cpp bench_scheduling.cpp
                            bench_prediction.cpp bench_motion.cpp bench_coaching.cpp
                            bench_safety.cpp bench_qp.cpp bench_fusion.cpp
                            bench_runtime.cpp bench_rsi.cpp bench_sim_executor.cpp
                            bench_dds.cpp)
target_compile_options(tandem_bench PRIVATE ${TANDEM_WARNINGS})
target_link_libraries(tandem_bench PRIVATE tandem_runtime tandem_sim tandem_interaction tandem_scheduling tandem_prediction tandem_safety
                      alglib_iface benchmark::benchmark_main)
tandem_use_pch(tandem_bench lib)
tandem_use_unity(tandem_bench)
