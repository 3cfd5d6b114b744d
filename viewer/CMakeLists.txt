# The replay viewer: index.html and one bundle (viewer.js: three.js, urdf-loader, @mcap/core and
# src/main.js) in build/viewer, made offline by esbuild from viewer/node_modules, which
# launch_scripts/bootstrap.sh installs from package-lock.json. Served by launch_scripts/view.sh.
find_program(IHU_NODE node REQUIRED)
set(IHU_ESBUILD ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild)
if(NOT EXISTS ${IHU_ESBUILD})
  message(FATAL_ERROR "viewer/node_modules has no esbuild: run launch_scripts/bootstrap.sh")
endif()
set(IHU_VIEWER_DIR ${PROJECT_BINARY_DIR}/viewer)
add_custom_command(
  OUTPUT ${IHU_VIEWER_DIR}/viewer.js ${IHU_VIEWER_DIR}/index.html
  COMMAND ${IHU_ESBUILD} ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --format=esm --minify
          --log-level=warning --outfile=${IHU_VIEWER_DIR}/viewer.js
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${IHU_VIEWER_DIR}/index.html
  DEPENDS src/main.js index.html package-lock.json
  COMMENT "Bundling the replay viewer (esbuild)"
  VERBATIM)
add_custom_target(viewer ALL DEPENDS ${IHU_VIEWER_DIR}/viewer.js ${IHU_VIEWER_DIR}/index.html)
