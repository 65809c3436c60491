# The command-line tool. Each subcommand's work is a function of its parsed request that returns
# the report (JSON and text), in the library posicast_commands (cli/commands/), unit-tested by
# tests/cli/test_commands.cpp; the executable only parses options and prints.
# Without posicast::sim the tool has no crane subcommand.
add_library(posicast_commands STATIC
  commands/report.cpp
  commands/shaper.cpp
  commands/export.cpp
  commands/predict.cpp
  commands/stream.cpp
  commands/sweep.cpp
  commands/sensitivity.cpp
  commands/advise.cpp
  commands/design.cpp
  commands/move.cpp
  commands/modal.cpp
  $<$<BOOL:${POSICAST_BUILD_SIM}>:commands/crane.cpp>
  $<$<BOOL:${POSICAST_BUILD_SIM}>:commands/identify.cpp>
  $<$<BOOL:${POSICAST_BUILD_SIM}>:commands/resonance.cpp>
)
target_include_directories(posicast_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(posicast_commands PUBLIC posicast::posicast nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

# The subcommands on a CLI11 app, shared by the tool and the option fuzzer (tests/fuzz).
add_library(posicast_app STATIC app.cpp app_design.cpp app_move.cpp options.cpp $<$<BOOL:${POSICAST_BUILD_SIM}>:app_crane.cpp>
            $<$<BOOL:${POSICAST_BUILD_SIM}>:app_identify.cpp> $<$<BOOL:${POSICAST_BUILD_SIM}>:app_resonance.cpp>)
target_link_libraries(posicast_app PUBLIC posicast_commands CLI11::CLI11 PRIVATE fmt::fmt)
set_target_properties(posicast_commands posicast_app PROPERTIES POSITION_INDEPENDENT_CODE ${POSICAST_LIBRARY_PIC})
posicast_unity(posicast_commands posicast_app)

add_executable(posicast_cli main.cpp)
set_target_properties(posicast_cli PROPERTIES OUTPUT_NAME posicast RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(posicast_cli PRIVATE posicast_app)
