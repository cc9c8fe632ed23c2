# Fuzz targets (fuzz/README.md). Each fuzz_<target>.cpp defines LLVMFuzzerTestOneInput and is built
#  * with -DDLC_FUZZ=ON (clang): as a libFuzzer binary fuzz_<target> (address and undefined
#    behaviour sanitizers on the whole build, see the top CMakeLists.txt); scripts/fuzz.sh runs them;
#  * otherwise (any compiler): as a corpus replay driver fuzz_replay_<target> that runs the seed
#    corpus fuzz/corpus/<target> and the regression inputs fuzz/regressions/<target> once, as a
#    ctest test.
set(DLC_FUZZ_TARGETS datagram reassembler request response lowlevel)
set(DLC_FUZZ_LIBS_datagram dlc_protocol)
set(DLC_FUZZ_LIBS_reassembler dlc_protocol)
set(DLC_FUZZ_LIBS_request dlc_server_core)
set(DLC_FUZZ_LIBS_response dlc_client_core)
set(DLC_FUZZ_LIBS_lowlevel dlc_robot)

foreach(target ${DLC_FUZZ_TARGETS})
  if(DLC_FUZZ)
    set(exe fuzz_${target})
    add_executable(${exe} fuzz_${target}.cpp)
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  else()
    set(exe fuzz_replay_${target})
    add_executable(${exe} fuzz_${target}.cpp replay_main.cpp)
    if(BUILD_TESTING)
      set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
        list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
      endif()
      add_test(NAME fuzz_replay_${target} COMMAND ${exe} ${inputs})
      set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT 120 LABELS unit)
    endif()
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${DLC_FUZZ_LIBS_${target}})
endforeach()

if(NOT DLC_FUZZ)
  # The seed-corpus generator: dlc_fuzz_seeds fuzz/corpus
  add_executable(dlc_fuzz_seeds make_seed_corpus.cpp)
  target_include_directories(dlc_fuzz_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(dlc_fuzz_seeds PRIVATE dlc_server_core dlc_robot dlc_cli)
endif()
