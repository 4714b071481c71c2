# `cmake --install build [--prefix P]`: the program, the Python package (with its extension) and
# the configs and presets, so that an installed granmd works outside the source tree:
#   P/bin/granmd
#   P/lib/pythonX.Y/<dist|site>-packages/granmd/   (`import granmd`; `granmd plot` runs it)
#   P/share/granmd/configs/ (configs/presets/ included: `granmd reproduce demo`)
# The package folder is chosen when installing, from the prefix given then: Debian's python3
# searches P/lib/pythonX.Y/dist-packages for P = /usr/local and /usr/lib/python3/dist-packages for
# /usr; any other prefix (~/.local, a venv, conda) gets the standard site-packages.
install(TARGETS granmd RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/configs/ DESTINATION share/granmd/configs)

# Without the extension (GRANMD_BUILD_PYTHON=OFF) the package still runs granmd plot and reproduce.
if(GRANMD_BUILD_PYTHON)
  set(GRANMD_INSTALL_EXTENSION "file(INSTALL \"$<TARGET_FILE:granmd_python>\" DESTINATION \"\${pydir}/granmd\")")
else()
  set(GRANMD_INSTALL_EXTENSION "")
endif()
execute_process(COMMAND ${GRANMD_PYTHON} -c "import sys; print(f'{sys.version_info[0]}.{sys.version_info[1]}')"
  OUTPUT_VARIABLE GRANMD_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
install(CODE "
  set(prefix \"\${CMAKE_INSTALL_PREFIX}\")
  if(prefix STREQUAL \"/usr\")
    set(pydir \"\${prefix}/lib/python3/dist-packages\")
  elseif(prefix STREQUAL \"/usr/local\")
    set(pydir \"\${prefix}/lib/python${GRANMD_PYTHON_VERSION}/dist-packages\")
  else()
    set(pydir \"\${prefix}/lib/python${GRANMD_PYTHON_VERSION}/site-packages\")
  endif()
  file(INSTALL \"${CMAKE_SOURCE_DIR}/python/granmd\" DESTINATION \"\${pydir}\"
       PATTERN \"__pycache__\" EXCLUDE PATTERN \"*.pyc\" EXCLUDE PATTERN \"_installed.py\" EXCLUDE
       PATTERN \"_granmd*.so\" EXCLUDE)
  ${GRANMD_INSTALL_EXTENSION}
  # Where the installed package finds the configs and the program (granmd/paths.py).
  file(WRITE \"\$ENV{DESTDIR}\${pydir}/granmd/_installed.py\"
       \"# written by cmake --install\\nDATA_DIR = '\${prefix}/share/granmd'\\nBINARY = '\${prefix}/bin/granmd'\\n\")
  message(STATUS \"granmd Python package: \${pydir}/granmd\")
")
