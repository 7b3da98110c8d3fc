# The 3-D viewer's page assets (`mambosim view`): three.js and uPlot from the npm registry, pinned
# by package-lock.json and installed with `npm ci` into this build tree, bundled with viewer/src by
# esbuild into one script and one style sheet, and compiled into mambosim as string constants
# (viewer_assets.cpp), so the command needs no file at run time and its page fetches nothing.
# Without npm the viewer is left out (mambosim view then says why), except under CI=true, where
# that is an error. puppeteer-core (a dev dependency) drives Chromium in the browser test.
option(MAMBOSIM_BUILD_VIEWER "Bundle the 3-D viewer (needs npm and the npm registry at build time)" ON)
set(dir ${CMAKE_CURRENT_BINARY_DIR})
set(MAMBOSIM_VIEWER_NODE_MODULES ${dir}/node_modules CACHE INTERNAL "the viewer's npm packages")
find_program(MAMBOSIM_NPM npm)
find_program(MAMBOSIM_NODE NAMES node nodejs)
set(reason "")
if(NOT MAMBOSIM_BUILD_VIEWER)
  set(reason "configured with -DMAMBOSIM_BUILD_VIEWER=OFF")
elseif(NOT MAMBOSIM_NPM OR NOT MAMBOSIM_NODE)
  set(reason "npm and node were not found when it was configured (scripts/setup-deps installs them)")
  if("$ENV{CI}" STREQUAL "true")
    message(FATAL_ERROR "the viewer needs npm and node (scripts/setup-deps installs them)")
  endif()
  message(WARNING "mambosim view is left out: ${reason}")
endif()

set(assets ${dir}/viewer_assets.cpp)
if(reason STREQUAL "")
  set(stamp ${dir}/node_modules/.package-lock.json)
  add_custom_command(OUTPUT ${stamp}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.json
            ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${dir}
    COMMAND ${MAMBOSIM_NPM} ci --no-audit --no-fund --loglevel=error
    WORKING_DIRECTORY ${dir}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "npm ci: three.js, uPlot, esbuild, puppeteer-core (viewer/package-lock.json)")
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.css)
  add_custom_command(OUTPUT ${dir}/bundle/viewer.js ${dir}/bundle/viewer.css
    COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${dir}/node_modules
            ${dir}/node_modules/.bin/esbuild ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.js --bundle --minify
            --format=iife --target=es2020 --charset=ascii --legal-comments=none --log-level=warning
            --outdir=${dir}/bundle
    DEPENDS ${sources} ${stamp}
    COMMENT "esbuild: the viewer's page script")
  add_custom_command(OUTPUT ${assets}
    COMMAND ${CMAKE_COMMAND} -DJS=${dir}/bundle/viewer.js -DCSS=${dir}/bundle/viewer.css -DOUT=${assets}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
    DEPENDS ${dir}/bundle/viewer.js ${dir}/bundle/viewer.css ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake)
else()
  add_custom_command(OUTPUT ${assets}
    COMMAND ${CMAKE_COMMAND} "-DREASON=${reason}" -DOUT=${assets} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake)
endif()
set(MAMBOSIM_VIEWER_MISSING "${reason}" CACHE INTERNAL "why the viewer is left out")
add_library(mambosim_viewer_assets STATIC ${assets})
target_include_directories(mambosim_viewer_assets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(mambosim_viewer_assets PUBLIC cxx_std_17)
