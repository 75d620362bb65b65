# The scene layer: 3D exports (PLY, glTF binary), the HTML viewer and the bench's HTML report. The
# pages' scripts (three.js + web/src for the viewer; Chart.js, its box plot plug-in and web/report
# for the report) are bundled by esbuild at build time and compiled into the library, so the
# installed binary writes pages with neither the source tree nor the network. Without node and npm
# the layer still builds, and writeHtmlViewer and writeBenchReport report that their bundle is
# missing.
option(VOXPRM_WITH_VIEWER "Bundle the HTML viewer (needs node and npm at build time)" ON)
find_program(VOXPRM_NODE NAMES node nodejs)
find_program(VOXPRM_NPM NAMES npm)

set(VOXPRM_VIEWER_BUNDLED OFF)
set(web ${PROJECT_SOURCE_DIR}/web)
set(web_work ${CMAKE_CURRENT_BINARY_DIR}/web)
if(VOXPRM_WITH_VIEWER AND VOXPRM_NODE AND VOXPRM_NPM)
  set(VOXPRM_VIEWER_BUNDLED ON)
  # npm ci in the build tree (never in the source tree), from the committed lock file.
  # --ignore-scripts: esbuild finds its platform binary package without its postinstall.
  add_custom_command(
    OUTPUT ${web_work}/npm-ci.stamp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${web_work}
    COMMAND ${CMAKE_COMMAND} -E copy ${web}/package.json ${web}/package-lock.json ${web_work}
    COMMAND ${VOXPRM_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${web_work}/npm-ci.stamp
    WORKING_DIRECTORY ${web_work}
    DEPENDS ${web}/package.json ${web}/package-lock.json
    COMMENT "npm ci: three.js, Chart.js, esbuild, playwright-core for the HTML pages"
    VERBATIM)
  file(GLOB viewer_js CONFIGURE_DEPENDS ${web}/src/*.js)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp ${web_work}/viewer.js
    COMMAND ${VOXPRM_NODE} ${web}/build.cjs --node-modules ${web_work}/node_modules
            --entry ${web}/src/main.js --js ${web_work}/viewer.js
            --cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp
    DEPENDS ${viewer_js} ${web}/build.cjs ${web_work}/npm-ci.stamp
    COMMENT "Bundling the HTML viewer (esbuild) into viewer_bundle.cpp"
    VERBATIM)
  file(GLOB report_js CONFIGURE_DEPENDS ${web}/report/*.js)
  add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_bundle.cpp ${web_work}/report.js
    COMMAND ${VOXPRM_NODE} ${web}/build.cjs --node-modules ${web_work}/node_modules
            --entry ${web}/report/main.js --js ${web_work}/report.js
            --cpp ${CMAKE_CURRENT_BINARY_DIR}/report_bundle.cpp
            --header voxprm/scene/report_bundle.h --function reportBundle
    DEPENDS ${report_js} ${web}/build.cjs ${web_work}/npm-ci.stamp
    COMMENT "Bundling the bench report (esbuild, Chart.js) into report_bundle.cpp"
    VERBATIM)
  set(bundle_source ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp
                    ${CMAKE_CURRENT_BINARY_DIR}/report_bundle.cpp)
else()
  set(bundle_source viewer_bundle_none.cpp report_bundle_none.cpp)
endif()
message(STATUS "voxprm: HTML viewer and bench report bundled ${VOXPRM_VIEWER_BUNDLED}")

voxprm_add_layer(scene
  SOURCES scene.cpp export_parts.cpp ply_export.cpp gltf_export.cpp html_text.cpp html_viewer.cpp
          bench_report.cpp voxel_sets.cpp
          ${bundle_source}
  PUBLIC_DEPS voxprm::problem voxprm::voxel
  # Header-only: nothing for an installed static library's consumers to link.
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# Tests that need node (each skipped with exit 77, visibly, when a tool is missing):
#  - browser.viewer (label "browser"): headless chromium via playwright-core loads pages made by
#    `voxprm view` and by a synthetic-scene fixture;
#  - browser.report (label "browser"): the same loads the report.html of a small `voxprm bench`;
#  - scene.gltf_validator (label "scene"): the Khronos glTF validator checks the .glb files.
if(VOXPRM_BUILD_TESTS)
  enable_testing()
  find_program(VOXPRM_CHROMIUM NAMES chromium chromium-browser)
  set(browser_dir ${PROJECT_SOURCE_DIR}/tests/browser)
  set(test_out ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
  if(VOXPRM_VIEWER_BUNDLED)
    add_executable(voxprm_scene_fixture ${browser_dir}/make_fixture.cpp)
    target_link_libraries(voxprm_scene_fixture PRIVATE voxprm::scene nlohmann_json::nlohmann_json
                          voxprm_warnings)
    set(node_test ${CMAKE_COMMAND} -E env NODE_PATH=${web_work}/node_modules ${VOXPRM_NODE})
    set(tools --voxprm $<TARGET_FILE:voxprm> --fixture $<TARGET_FILE:voxprm_scene_fixture>
              --data ${PROJECT_SOURCE_DIR}/data/omplapp)
    add_test(NAME scene.gltf_validator
             COMMAND ${node_test} ${browser_dir}/gltf_validate.cjs ${tools} --out ${test_out}/gltf)
  else()
    add_test(NAME scene.gltf_validator
             COMMAND sh -c "echo 'scene.gltf_validator skipped: node + npm not found at configure time'; exit 77")
  endif()
  if(VOXPRM_VIEWER_BUNDLED AND VOXPRM_CHROMIUM)
    add_test(NAME browser.report
             COMMAND ${node_test} ${browser_dir}/report_test.cjs --chromium ${VOXPRM_CHROMIUM}
                     --voxprm $<TARGET_FILE:voxprm> --data ${PROJECT_SOURCE_DIR}/data/omplapp
                     --out ${test_out}/report)
    add_test(NAME browser.viewer
             COMMAND ${node_test} ${browser_dir}/viewer_test.cjs --chromium ${VOXPRM_CHROMIUM}
                     ${tools} --out ${test_out})
  else()
    set(why "the HTML viewer bundle (node + npm at build time)")
    if(VOXPRM_VIEWER_BUNDLED)
      set(why "chromium")
    endif()
    add_test(NAME browser.viewer
             COMMAND sh -c "echo 'browser.viewer skipped: ${why} not found at configure time'; exit 77")
    add_test(NAME browser.report
             COMMAND sh -c "echo 'browser.report skipped: ${why} not found at configure time'; exit 77")
  endif()
  set_tests_properties(browser.viewer browser.report PROPERTIES LABELS browser SKIP_RETURN_CODE 77
                       TIMEOUT 300)
  set_tests_properties(scene.gltf_validator PROPERTIES LABELS scene SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
