# The page `smclab animate --out arm.html` writes (docs/animate.md): viewer/src/arm_viewer.js and
# three.js (npm, viewer/package-lock.json) bundled by esbuild into one script, which smclab puts
# inside the page with the run's frames. Needs Node.js and `npm ci --prefix viewer` before cmake
# (.ci/install-deps does both); without them smclab is built all the same and `animate` says
# what is missing (a .gif or .mp4 is drawn by matplotlib and needs neither).
set(smclab_esbuild "${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/esbuild")
set(smclab_viewer_bundle "${PROJECT_BINARY_DIR}/viewer/arm_viewer.js")
if(EXISTS "${smclab_esbuild}" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/node_modules/three")
  file(GLOB smclab_viewer_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.js")
  add_custom_command(
    OUTPUT "${smclab_viewer_bundle}"
    COMMAND "${smclab_esbuild}" "${CMAKE_CURRENT_SOURCE_DIR}/src/arm_viewer.js" --bundle
            --format=iife --minify --legal-comments=eof --target=es2020 --log-level=warning
            "--outfile=${smclab_viewer_bundle}"
    DEPENDS ${smclab_viewer_sources} "${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json"
    WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
    COMMENT "Bundling the arm viewer (three.js) with esbuild"
    VERBATIM)
  add_custom_target(smclab_viewer ALL DEPENDS "${smclab_viewer_bundle}")
  add_dependencies(smclab_cli smclab_viewer)
  set(SMCLAB_VIEWER ON PARENT_SCOPE)
  install(FILES "${smclab_viewer_bundle}" DESTINATION share/smclab/viewer)
  message(STATUS "smclab: the arm viewer (three.js) is bundled for smclab animate")
else()
  set(SMCLAB_VIEWER OFF PARENT_SCOPE)
  message(WARNING "smclab: no arm viewer for smclab animate --out *.html: run "
                  "`npm ci --prefix viewer` (Node.js, npm) and reconfigure")
endif()
install(FILES src/arm.html DESTINATION share/smclab/viewer)
