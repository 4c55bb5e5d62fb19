# Writes build_info.cc with the current git revision and whether the tree was clean;
# configure_file leaves the file (and so the build) untouched when nothing changed.
# Clean: no tracked file modified and no untracked file outside .gitignore, results/ left
# out (the commands write there; a second tools/reproduce.sh must not call its own outputs
# dirt). tools/reproduce.sh runs the same check before it writes results/paper.
set(GIT_REVISION "unknown")
set(GIT_TREE "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE _rev OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
  if(_rc EQUAL 0 AND _rev)
    set(GIT_REVISION ${_rev})
    execute_process(COMMAND ${GIT_EXECUTABLE} status --porcelain --untracked-files=normal -- .
                            ":(exclude)results"
                    WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE _dirty
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
      set(GIT_TREE "unknown")
    elseif(_dirty)
      string(APPEND GIT_REVISION "-dirty")
      set(GIT_TREE "dirty")
    else()
      set(GIT_TREE "clean")
    endif()
  endif()
endif()
configure_file(${SOURCE_DIR}/cmake/build_info.cc.in ${OUTPUT} @ONLY)
