# Run at every build (the oobleck_build_commit target): writes OUT with the source commit as
# `git describe --always --dirty` says it, BUILD_TYPE and COMPILER, rewriting it only when it
# changed, so only src/util/build_info.cpp recompiles after a commit.
# Outside git: "unknown (not built from git)".
execute_process(COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE failed)
if(failed OR commit STREQUAL "")
  set(commit "unknown (not built from git)")
endif()
set(text "// Written by cmake/build_commit.cmake at build time; do not edit.\n#define OOBLECK_SOURCE_COMMIT \"${commit}\"\n#define OOBLECK_BUILD_TYPE \"${BUILD_TYPE}\"\n#define OOBLECK_COMPILER \"${COMPILER}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
