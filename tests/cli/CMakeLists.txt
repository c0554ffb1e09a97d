# CLI smoke tests: help, version, info on every example, and malformed files (exit 1, one line on stderr).
set(CLI $<TARGET_FILE:carepath_cli>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
set(EXAMPLES ${PROJECT_SOURCE_DIR}/examples/environments)

add_test(NAME cli_help COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} -DARGS=--help -DEXIT=0 -DSTDOUT_REGEX=info -P ${EXPECT})
add_test(NAME cli_version COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} -DARGS=--version -DEXIT=0
         "-DSTDOUT_REGEX=^carepath ${PROJECT_VERSION}\n$" -P ${EXPECT})
add_test(NAME cli_no_command_prints_help COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} -DEXIT=0 -DSTDOUT_REGEX=Subcommands -P ${EXPECT})
add_test(NAME cli_unknown_option COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} -DARGS=--frobnicate -DEXIT=2 -P ${EXPECT})
foreach(env bungalow living_area csi_cobot)
  add_test(NAME cli_info_${env} COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} "-DARGS=info;${EXAMPLES}/${env}.json"
           -DEXIT=0 "-DSTDOUT_REGEX=${env}: [0-9]+ nodes, [0-9]+ edges" -P ${EXPECT})
  add_test(NAME cli_info_json_${env} COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} "-DARGS=info;--json;${EXAMPLES}/${env}.json"
           -DEXIT=0 "-DSTDOUT_REGEX=\"connected\": true" -P ${EXPECT})
endforeach()
add_test(NAME cli_info_bungalow_facts COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} "-DARGS=info;${EXAMPLES}/bungalow.json"
         -DEXIT=0 "-DSTDOUT_REGEX=30 nodes, 60 edges \\(120 moves\\).*safe nodes:   13 14 20 24" -P ${EXPECT})
add_test(NAME cli_info_malformed COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=info;${CMAKE_CURRENT_SOURCE_DIR}/data/edge_to_unknown_node.json" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=edge_to_unknown_node.json: /edges/1/to: edge end 31 is not a node" -P ${EXPECT})
add_test(NAME cli_info_invalid_json COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=info;${CMAKE_CURRENT_SOURCE_DIR}/data/invalid.json" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=invalid.json: invalid JSON at line 3" -P ${EXPECT})
add_test(NAME cli_info_missing_file COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} "-DARGS=info;/nonexistent/home.json"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=/nonexistent/home.json: cannot open" -P ${EXPECT})
add_test(NAME cli_info_disconnected_warns COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=info;${CMAKE_CURRENT_SOURCE_DIR}/data/disconnected.json" -DEXIT=0
         "-DSTDERR_REGEX=warning: the graph is not connected" "-DSTDOUT_REGEX=connected:    no" -P ${EXPECT})
