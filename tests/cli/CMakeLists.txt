# CLI smoke tests: help, version, info on every example, and malformed files (exit 1, one line on stderr).
set(CLI $<TARGET_FILE:carepath_cli>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
set(EXAMPLES ${PROJECT_SOURCE_DIR}/examples/environments)

add_test(NAME cli_help COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} -DARGS=--help -DEXIT=0 -DSTDOUT_REGEX=info -P ${EXPECT})
add_test(NAME cli_version COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} -DARGS=--version -DEXIT=0
         "-DSTDOUT_REGEX=^carepath ${PROJECT_VERSION}\n$" -P ${EXPECT})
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

add_test(NAME cli_plan_figure3 COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=plan;${EXAMPLES}/bungalow.json;--from;25;--to;17;--human;15;--human-to;6"
         -DEXIT=0 "-DSTDOUT_REGEX=distance     25 10 11 14 17.*selected     probability" -P ${EXPECT})
add_test(NAME cli_plan_json_york2022 COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=plan;${EXAMPLES}/bungalow.json;--from;25;--to;17;--profile;york2022;--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"selected\": \"distance\"" -P ${EXPECT})
add_test(NAME cli_plan_unknown_node COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=plan;${EXAMPLES}/bungalow.json;--from;25;--to;99" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--to 99: no such node" -P ${EXPECT})
# Issue 20: the executive's answer when no candidate is safe, and refused non-walks.
add_test(NAME cli_plan_no_safe_path COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=plan;${EXAMPLES}/bungalow.json;--from;25;--to;17;--human;25"
         -DEXIT=0 "-DSTDOUT_REGEX=action       hold: the first move 25 -> 10 has Ps 0, below the executive's threshold 0.9\n" -P ${EXPECT})
# Issue 21's re-read: the action follows the executive's first-move rule, also when the path validates to 0.
add_test(NAME cli_plan_action_follows_the_first_move COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=plan;${EXAMPLES}/bungalow.json;--from;25;--to;17;--human;17"
         -DEXIT=0 "-DSTDOUT_REGEX=action       move 25 -> 10 \\(Ps 0.97\\); the selected path's validated P.success. is 0"
         -P ${EXPECT})
add_test(NAME cli_plan_product_on_validated_map COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=plan;${EXAMPLES}/bungalow.json;--from;25;--to;17;--human;15;--human-to;6"
         -DEXIT=0 "-DSTDOUT_REGEX=distance     25 10 11 14 17  length 3.100  prod Ps 0.000000  validated P.success. 0.0000000000"
         -P ${EXPECT})
add_test(NAME cli_render_refuses_a_non_walk COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=render;${EXAMPLES}/bungalow.json;--path;25,17;-o;-" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--path: no edge 25 -> 17 in .*bungalow.json" -P ${EXPECT})
add_test(NAME cli_render_panels COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=render;${EXAMPLES}/bungalow.json;--from;25;--to;17;--human;15;--human-to;6;--panels;--touch-scale;0.95;--json;-o;${CMAKE_CURRENT_BINARY_DIR}/panels.svg"
         -DEXIT=0 "-DSTDOUT_REGEX=\"title\": \"\\(a\\) conflicted paths.*\"conflict_nodes\": \\[[^]]*11.*\"title\": \"\\(b\\) updated path"
         -DFILE=${CMAKE_CURRENT_BINARY_DIR}/panels.svg "-DFILE_REGEX=<g transform=.*robot's start \\(25\\).*<g transform="
         -P ${EXPECT})
add_test(NAME cli_render_panels_need_a_human COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=render;${EXAMPLES}/bungalow.json;--from;25;--to;17;--panels" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--panels draws the plan before and after" -P ${EXPECT})
add_test(NAME cli_export_refuses_a_non_walk COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=export-prism;${EXAMPLES}/bungalow.json;--path;25,17" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--path: no edge 25 -> 17 in .*bungalow.json" -P ${EXPECT})
add_test(NAME cli_check_york_exact COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.tra;--lab;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.lab;-p;Pmax=? [F \"goal\"];--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715" -P ${EXPECT})
# --explicit DIR reads the folder's .sta only for a property that reads a variable: a broken .sta does not stop a
# label-only check, and is named when a property needs it.
add_test(NAME cli_check_explicit_skips_an_unneeded_sta COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--explicit;${CMAKE_CURRENT_SOURCE_DIR}/data/explicit_bad_sta;-p;Pmax=? [F \"goal\"];--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715" -P ${EXPECT})
add_test(NAME cli_check_explicit_reads_the_sta_a_property_needs COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--explicit;${CMAKE_CURRENT_SOURCE_DIR}/data/explicit_bad_sta;--const;final=24;-p;Pmax=? [ F (end & s=final) ]"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=explicit_bad_sta/m.sta:3: expected the state's values" -P ${EXPECT})
# ... and its reward files only for a reward property: a broken .trew does not stop a P property, and is named
# when an R property needs it.
add_test(NAME cli_check_explicit_skips_unneeded_rewards COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--explicit;${CMAKE_CURRENT_SOURCE_DIR}/data/explicit_bad_rewards;-p;Pmax=? [F \"goal\"];--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715" -P ${EXPECT})
add_test(NAME cli_check_explicit_reads_the_rewards_a_property_needs COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--explicit;${CMAKE_CURRENT_SOURCE_DIR}/data/explicit_bad_rewards;-p;Pmax=? [F \"goal\"];-p;Rmax=? [F \"goal\"]"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=explicit_bad_rewards/m.trew:1: the header says 3 states, the model has 9" -P ${EXPECT})
# Gauss–Seidel without fused multiply-adds on a York model that iterates: PRISM's -exact value
# 376507015625000000/379725214634944101 = 0.99152492674725859... within the absolute epsilon 1e-12.
add_test(NAME cli_check_york_vi_no_fma COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_free_000_s22_f12.tra;--lab;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_free_000_s22_f12.lab;-p;Pmax=? [F \"goal\"];--method;vi;--epsilon;1e-12;--absolute;--no-fma;--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.99152492674[67].*\"iterations\": [1-9].*gauss-seidel" -P ${EXPECT})
# The paper's property as PRISM wrote it, on the explicit files with their .sta and `final` as a constant:
# PRISM -exact 98023046875/99837566668 = 0.9818252802671563 (the same model as cli_check_york_exact).
add_test(NAME cli_check_york_sta_const COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.tra;--lab;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.lab;--sta;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.sta;--const;final=24;-p;Pmax=? [ F (end & s=final) ];--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715" -P ${EXPECT})
add_test(NAME cli_check_props_constant_and_label COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.tra;--lab;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.lab;--sta;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.sta;--props;${CMAKE_CURRENT_SOURCE_DIR}/data/york_fixed_000.props;--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715" -P ${EXPECT})
add_test(NAME cli_check_bad_const COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24.tra;--const;final;-p;Pmax=? [F \"goal\"]"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=--const 'final': expected NAME=INTEGER" -P ${EXPECT})
# A .tra from a pipe: read once, by the reader (check's memory warming reads only a regular file's header).
find_program(BASH bash)
if(BASH)
  set(YORK_EXPLICIT ${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24)
  add_test(NAME cli_check_tra_from_a_pipe COMMAND ${BASH} -c
           "\"$1\" check --tra <(cat \"$2.tra\") --lab \"$2.lab\" -p 'Pmax=? [F \"goal\"]'" -- ${CLI} ${YORK_EXPLICIT})
  set_tests_properties(cli_check_tra_from_a_pipe PROPERTIES PASS_REGULAR_EXPRESSION "value 0\\.9818252802671")
endif()
add_test(NAME cli_check_malformed_tra COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${CMAKE_CURRENT_SOURCE_DIR}/data/bad.tra;-p;Pmax=? [F \"goal\"]" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=bad.tra:4: state 0, choice 0: probabilities sum to 0.9" -P ${EXPECT})
add_test(NAME cli_mission_golden_start1 COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=mission;${EXAMPLES}/bungalow.json;--start;1;--mission;code_mission_one;--profile;york2022;--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"plan\": \\[[^]]*1,[^]]*3,[^]]*6,[^]]*16,[^]]*12,[^]]*9,[^]]*29,[^]]*28,[^]]*24,[^]]*22[^]]*\\].*\"success_product\": 0.731063618997162" -P ${EXPECT})
add_test(NAME cli_mission_unknown_task COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=mission;${EXAMPLES}/bungalow.json;--start;1;--tasks;3,40" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=task 40 is not a node" -P ${EXPECT})
add_test(NAME cli_export_prism COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=export-prism;${EXAMPLES}/bungalow.json;--path;25,10,11,14,17"
         -DEXIT=0 "-DSTDOUT_REGEX=const int a_s25 = 2;.*\\[s25_s10\\] \\(s=25\\) & \\(a_s25=2\\) & \\(!end\\) -> 0.97:\\(s'=10\\) \\+ 0.030000000000000027:\\(s'=25\\) \\+ 0:\\(s'=0\\)" -P ${EXPECT})
add_test(NAME cli_export_prism_bad_path COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=export-prism;${EXAMPLES}/bungalow.json;--path;25,17" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--path: no edge 25 -> 17" -P ${EXPECT})
add_test(NAME cli_render_figure3 COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=render;${EXAMPLES}/bungalow.json;--from;25;--to;17;--human;15;--human-to;6"
         -DEXIT=0 "-DSTDOUT_REGEX=^<svg.*probability [(]selected[)].*</svg>" -P ${EXPECT})
add_test(NAME cli_render_json COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=render;${EXAMPLES}/living_area.json;--path;1,2;--json" -DEXIT=0 "-DSTDOUT_REGEX=\"positions\": \"file\".*\"svg\": \"<svg" -P ${EXPECT})
add_test(NAME cli_export_prism_json COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=export-prism;${EXAMPLES}/bungalow.json;--path;25,10;--json" -DEXIT=0 "-DSTDOUT_REGEX=\"final\": 10.*\"model\": " -P ${EXPECT})

# carepath simulate / merge (issue 5).
add_test(NAME cli_simulate_json COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--uncertainty;0:1:0.5;--episodes;50;--json;--quiet"
         -DEXIT=0 "-DSTDOUT_REGEX=\"levels\".*\"uncertainty\": 0.5.*\"uncertainty\": 1.0.*\"max_redirects\"" -P ${EXPECT})
add_test(NAME cli_simulate_table COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--profile;york2022;--uncertainty;0.3;--episodes;40;--threads;2"
         -DEXIT=0 "-DSTDOUT_REGEX=mission 'code_mission_one'.*validation off.* 0.30 .*98.63" -P ${EXPECT})
add_test(NAME cli_simulate_trace COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--uncertainty;0.3;--episodes;0;--trace;5"
         -DEXIT=0 "-DSTDOUT_REGEX=episode 5 at uncertainty 0.3: robot starts at [0-9]+.*step   1: .*=> (success|stuck|catastrophic)"
         -P ${EXPECT})
add_test(NAME cli_simulate_bad_level COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--uncertainty;0,1.5" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--uncertainty: 1.5 is outside \\[0, 1\\]" -P ${EXPECT})
add_test(NAME cli_simulate_bad_range COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--uncertainty;0:1" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=a range is FROM:TO:STEP" -P ${EXPECT})
add_test(NAME cli_simulate_bad_shard COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--shard;3/2" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--shard '3/2': expected K/N with 1 <= K <= N" -P ${EXPECT})
add_test(NAME cli_simulate_unknown_mission COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--mission;tidy_up" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=bungalow.json: no mission 'tidy_up' \\(missions: paper_evaluation" -P ${EXPECT})
add_test(NAME cli_simulate_bad_set COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--set;round_draw=maybe" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--set round_draw=maybe: not a value" -P ${EXPECT})
add_test(NAME cli_merge_missing COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=merge;/nonexistent/shard1" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=/nonexistent/shard1: no such file \\(expected a result of carepath simulate --out\\)" -P ${EXPECT})
add_test(NAME cli_merge_equals_single_run COMMAND ${CMAKE_COMMAND} -DCLI=${CLI} -DENV=${EXAMPLES}/bungalow.json
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/merge_check -P ${CMAKE_CURRENT_SOURCE_DIR}/merge_check.cmake)
add_test(NAME cli_merge_refuses_another_home COMMAND ${CMAKE_COMMAND} -DCLI=${CLI} -DENV=${EXAMPLES}/bungalow.json
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/merge_mismatch -P ${CMAKE_CURRENT_SOURCE_DIR}/merge_mismatch.cmake)
# Issue 21: strategies, comparisons, phased missions.
add_test(NAME cli_compare_strategies COMMAND ${CMAKE_COMMAND} -DCLI=${CLI} -DENV=${EXAMPLES}/bungalow.json
         -DOTHER_ENV=${EXAMPLES}/living_area.json -DWORK=${CMAKE_CURRENT_BINARY_DIR}/compare_check
         -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_check.cmake)
add_test(NAME cli_mission_phases COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=mission;${EXAMPLES}/bungalow.json;--start;1;--mission;future_work_phases;--profile;york2022"
         -DEXIT=0 "-DSTDOUT_REGEX=phase 0: 1 [0-9 ]+ 22  product.*the human does 1 while the robot waits at the start.*phase 1: 22 [0-9 ]+ 22  product.*2 task events"
         -P ${EXPECT})
add_test(NAME cli_simulate_phases COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/csi_cobot.json;--mission;future_work_phases;--episodes;100;--uncertainty;0,1;--quiet;--threads;2"
         -DEXIT=0 "-DSTDOUT_REGEX=mission 'future_work_phases' \\(2 phases, 9 robot tasks, 2 human tasks, 2 events\\)"
         -P ${EXPECT})
add_test(NAME cli_mission_human_task_without_human COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=info;${CMAKE_CURRENT_SOURCE_DIR}/data/human_task_without_human.json" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=human_task_without_human.json: /missions/0/phases/0/human: human tasks in a mission with"
         -P ${EXPECT})
add_test(NAME cli_generate_home COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=generate-home;--layout;corridor-rooms;--nodes;1000;--seed;3;--out;${CMAKE_CURRENT_BINARY_DIR}/generated_1000.json"
         -DEXIT=0 "-DSTDOUT_REGEX=generated_corridor-rooms_1000_s3 \\(1000 nodes" -P ${EXPECT})
add_test(NAME cli_generate_missions COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=generate-missions;${EXAMPLES}/bungalow.json;--count;5;--seed;4;--human-rate;0.2;--out;${CMAKE_CURRENT_BINARY_DIR}/bungalow_random.json"
         -DEXIT=0 "-DSTDOUT_REGEX=bungalow with 5 random missions \\(random_4_0 .. random_4_4\\)" -P ${EXPECT})
add_test(NAME cli_generate_missions_too_many COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=generate-missions;${EXAMPLES}/living_area.json;--tasks;25;--out;${CMAKE_CURRENT_BINARY_DIR}/x.json"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=25 distinct tasks and a start need 26 nodes; the environment has 20"
         -P ${EXPECT})
add_test(NAME cli_simulate_random_missions COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/living_area.json;--random-missions;3;--mission-tasks;5;--mission-human-rate;0.3;--episodes;50;--uncertainty;0,1;--quiet;--threads;2"
         -DEXIT=0 "-DSTDOUT_REGEX=random missions 0..2 \\(random_mission seed 1: tasks 5.*pooled.*replans"
         -P ${EXPECT})
add_test(NAME cli_simulate_random_missions_and_mission COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/living_area.json;--random-missions;3;--mission;future_work_phases;--episodes;5"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=--random-missions and --mission: give one of them" -P ${EXPECT})
add_test(NAME cli_simulate_trace_phases COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--mission;future_work_phases;--trace;0;--episodes;0;--uncertainty;0.2"
         -DEXIT=0 "-DSTDOUT_REGEX=\\(phase 0 of 2;.*robot waits at [0-9]+ .*-- phase 1 begins"
         -P ${EXPECT})
# Issue 20: no command prints the help and fails; an unknown one is named; short messages; PRISM text as --tra.
add_test(NAME cli_no_command COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} "-DARGS=" -DEXIT=2
         "-DSTDERR_REGEX=Usage: carepath.*Subcommands:" -P ${EXPECT})
add_test(NAME cli_unknown_command COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} "-DARGS=frobnicate" -DEXIT=2
         -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=unknown command 'frobnicate' \\(commands: info, check, plan," -P ${EXPECT})
add_test(NAME cli_check_epsilon_zero COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--drn;x.drn;-p;P=? [F \"a\"];--epsilon;0" -DEXIT=2
         "-DSTDERR_REGEX=^--epsilon: '0' is not a number above 0\n" -P ${EXPECT})
add_test(NAME cli_check_prism_text_as_tra COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${PROJECT_SOURCE_DIR}/tests/data/york/models/york_fixed_000_dist_s8_f24.prism;-p;Pmax=? [F \"goal\"]"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=this is PRISM-language text \\(it begins with 'mdp'\\).*without --tra"
         -P ${EXPECT})
add_test(NAME cli_mission_without_end_says_so COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=mission;${EXAMPLES}/bungalow.json;--start;5;--tasks;3;6;9" -DEXIT=0
         "-DSTDOUT_REGEX=no end node: the order ends at its last task" -P ${EXPECT})
# Issue 20: counts in words as English has them; the trace CSV's waypoint column is named for what it holds.
add_test(NAME cli_simulate_trace_counts_in_words COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--uncertainty;0.3;--episodes;0;--trace;0;--out;${CMAKE_CURRENT_BINARY_DIR}/trace_words"
         -DEXIT=0 "-DSTDOUT_REGEX==> [a-z]+ after [0-9]+ steps, (1 hold|([02-9]|[1-9][0-9]+) holds), (1 redirect|([02-9]|[1-9][0-9]+) redirects), "
         -DFILE=${CMAKE_CURRENT_BINARY_DIR}/trace_words/trace_u0.3_e0.csv "-DFILE_REGEX=^step,robot_from,robot_target,.*,human_task,waypoint_index,phase\n"
         -P ${EXPECT})
# Issue 20: only what reproduces Table 1 is compared with it.
add_test(NAME cli_simulate_paper_is_not_compared_with_table1 COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${EXAMPLES}/bungalow.json;--uncertainty;0.3;--episodes;40;--threads;2"
         -DEXIT=0 "-DSTDOUT_REGEX=not compared with the paper's Table 1.*\n 0.30 +[0-9.]+ +[0-9]+ +[0-9]+ +[0-9]+\\+[0-9]+ +[0-9]+ +[0-9.]+ +[0-9]+ +[0-9.]+ +[0-9]+\n[0-9]+ episodes"
         -P ${EXPECT})

# PRISM-language models read natively. York model 000: PRISM -exact 98023046875/99837566668 = 0.9818252802671563,
# Rmin 70161827500/24959391667 = 2.81103916457885.
set(YORK_MODELS ${PROJECT_SOURCE_DIR}/tests/data/york/models)
set(BENCH_SOURCES ${PROJECT_SOURCE_DIR}/tests/data/benchmarks)
set(PRISM_CLI $<TARGET_FILE:carepath_prism>)
add_test(NAME cli_check_prism_language COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${YORK_MODELS}/york_fixed_000_dist_s8_f24.prism;${PROJECT_SOURCE_DIR}/tests/data/york/york.props"
         -DEXIT=0 "-DSTDOUT_REGEX=mdp, 9 states \\(1 initial\\), 22 transitions, 10 choices, 2 deadlocks fixed.*Pmax=\\? \\[ F \\(end & s=final\\) \\]\n  value 0.98182528026715.*R\\{\"distance\"\\}min=\\? \\[ F end \\]\n  value 2.811039164578" -P ${EXPECT})
add_test(NAME cli_check_prism_json_counts COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${YORK_MODELS}/york_fixed_000_dist_s8_f24.prism;-p;Pmax=? [F (end & s=final)];--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715.*\"states\": 9,.*\"transitions\": 22,.*\"choices\": 10,.*\"initial_states\": 1,.*\"deadlocks\": 2.*\"build\": [0-9]" -P ${EXPECT})
# An experiment: MAX=1:2 gives one block per value; PRISM builds 677 states for N=16, MAX=2 and
# P=? [ F "bm_1" ] = 0.0004233334437734179 (results.csv, PRISM -exact).
add_test(NAME cli_check_prism_const_range COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${BENCH_SOURCES}/brp_N16_MAX2/brp_N16_MAX2.pm;${BENCH_SOURCES}/brp_N16_MAX2/brp_N16_MAX2.props;--const;N=16,MAX=1:2"
         -DEXIT=0 "-DSTDOUT_REGEX=dtmc \\(MAX=1, N=16\\).*dtmc \\(MAX=2, N=16\\), 677 states.*P=\\? \\[ F \"bm_1\" \\]\n  value 0.00042333344377341" -P ${EXPECT})
add_test(NAME cli_check_prism_missing_const COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${BENCH_SOURCES}/brp_N16_MAX2/brp_N16_MAX2.pm;-p;P=? [F s=5]" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=constant N \\(int\\).*has no value: give it with --const N=VALUE" -P ${EXPECT})
add_test(NAME cli_check_prism_range_error COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${CMAKE_CURRENT_SOURCE_DIR}/data/out_of_range.pm;-p;P=? [F x=2]" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=out_of_range.pm:3:3: the update x'=x\\+1 gives 3, outside the range \\[0..2\\] of x, in state \\(x=2\\), command 1 of module m" -P ${EXPECT})
add_test(NAME cli_check_prism_state_limit COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${BENCH_SOURCES}/csma2_2/csma2_2.nm;--max-states;100;-p;Pmax=? [F s1=4]" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=csma2_2.nm: the model has more than 100 reachable states" -P ${EXPECT})
add_test(NAME cli_check_prism_export COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/prism_export
         -DMODEL=${BENCH_SOURCES}/csma2_2/csma2_2.nm -DEXPECTED=${BENCH_SOURCES}/csma2_2 -P ${CMAKE_CURRENT_SOURCE_DIR}/prism_export.cmake)

# PRISM's own command line, as the seed's Prism.py calls it: the token after "Result:" and the two files.
add_test(NAME cli_prism_seed_invocation COMMAND ${CMAKE_COMMAND} -DCOMMAND=${PRISM_CLI} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/prism_seed
         -DMODEL=${YORK_MODELS}/york_fixed_000_dist_s8_f24.prism -P ${CMAKE_CURRENT_SOURCE_DIR}/prism_seed.cmake)
add_test(NAME cli_prism_subcommand_props COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=prism;${YORK_MODELS}/york_fixed_000_dist_s8_f24.prism;${PROJECT_SOURCE_DIR}/tests/data/york/york.props;-prop;3;-explicit;-gs"
         -DEXIT=0 "-DSTDOUT_REGEX=Note: switch -explicit accepted and ignored.*Result: 2.81103916457885[0-9]* \\(floating point, direct: no iteration\\)" -P ${EXPECT})
add_test(NAME cli_prism_const_experiment COMMAND ${CMAKE_COMMAND} -DCOMMAND=${PRISM_CLI}
         "-DARGS=${BENCH_SOURCES}/brp_N16_MAX2/brp_N16_MAX2.pm;-pctl;P=? [ F s=5 ];-const;N=16,MAX=2"
         -DEXIT=0 "-DSTDOUT_REGEX=Model constants: MAX=2, N=16.*States:      677 \\(1 initial\\).*Result: 4.23333443773417[0-9]*E-4 \\(floating point, direct: no iteration\\)" -P ${EXPECT})
add_test(NAME cli_prism_error COMMAND ${CMAKE_COMMAND} -DCOMMAND=${PRISM_CLI}
         "-DARGS=${CMAKE_CURRENT_SOURCE_DIR}/data/out_of_range.pm;-pctl;P=? [ F x=2 ]"
         -DEXIT=1 "-DSTDOUT_REGEX=\nError: .*out_of_range.pm:3:3: the update x'=x\\+1 gives 3" -P ${EXPECT})
add_test(NAME cli_prism_unknown_switch COMMAND ${CMAKE_COMMAND} -DCOMMAND=${PRISM_CLI}
         "-DARGS=${YORK_MODELS}/york_fixed_000_dist_s8_f24.prism;-frobnicate"
         -DEXIT=1 "-DSTDOUT_REGEX=Error: .*frobnicate" -P ${EXPECT})
# PRISM's regression runner over the in-repo copy of its suite: every RESULT in scope passes.
add_test(NAME cli_test_prism_suite_copy COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=test;${PROJECT_SOURCE_DIR}/tests/data/prism-tests;--quiet;--threads;2"
         -DEXIT=0 "-DSTDOUT_REGEX=[0-9][0-9][0-9] passed, 0 failed, [0-9]+ skipped" -P ${EXPECT})
# A failing RESULT fails the run (exit 1) and says what was expected.
add_test(NAME cli_test_wrong_result COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=test;${PROJECT_SOURCE_DIR}/tests/cli/data/wrong_result.pm"
         -DEXIT=1 "-DSTDOUT_REGEX=FAIL .*expected 0.6, got 0.5.*0 passed, 1 failed, 0 skipped" -P ${EXPECT})
# PRISM -exact's fraction for the first York model (results.csv value_exact_rational).
add_test(NAME cli_check_york_exact_rational COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${PROJECT_SOURCE_DIR}/tests/data/york/models/york_fixed_000_dist_s8_f24.prism;-p;Pmax=? [ F (end & s=final) ];--exact;--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"guarantee\": \"exact-rational\".*\"exact\": \"98023046875/99837566668\"" -P ${EXPECT})

# Issue 23: hostile input from the command line gets an error naming what is wrong (exit 1, or 2 for an
# option CLI11 refuses), never a crash, a wrapped count or a silently wrong run.
set(BUNGALOW ${EXAMPLES}/bungalow.json)
set(YORK_EXPLICIT ${PROJECT_SOURCE_DIR}/tests/data/york/explicit/york_fixed_000_dist_s8_f24)
add_test(NAME cli_hostile_negative_episodes COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${BUNGALOW};--episodes;-1" -DEXIT=2 "-DSTDERR_REGEX=--episodes: '-1' is not a whole number" -P ${EXPECT})
add_test(NAME cli_hostile_negative_seed COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${BUNGALOW};--seed;-5;--episodes;1" -DEXIT=2 "-DSTDERR_REGEX=--seed: '-5' is not a whole number" -P ${EXPECT})
add_test(NAME cli_hostile_too_many_episodes COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${BUNGALOW};--episodes;18446744073709551615" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=18446744073709551615 episodes per level: more than the 1000000000000" -P ${EXPECT})
add_test(NAME cli_hostile_tiny_step COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${BUNGALOW};--uncertainty;0:1:1e-20;--episodes;1" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=1e\\+20 levels, more than the 10000 a campaign may have" -P ${EXPECT})
add_test(NAME cli_hostile_trace_outside_the_run COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=simulate;${BUNGALOW};--trace;30;--episodes;10" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=--trace 30: the run's episodes are 0..9" -P ${EXPECT})
add_test(NAME cli_hostile_epsilon_nan COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${YORK_EXPLICIT}.tra;-p;Pmax=? [F \"goal\"];--epsilon;nan" -DEXIT=2
         "-DSTDERR_REGEX=--epsilon: 'nan' is not a finite number" -P ${EXPECT})
add_test(NAME cli_hostile_props_folder COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${YORK_EXPLICIT}.tra;--props;${CMAKE_CURRENT_SOURCE_DIR}/data" -DEXIT=1 -DONE_LINE_STDERR=ON
         "-DSTDERR_REGEX=data: is a folder, not a file" -P ${EXPECT})
add_test(NAME cli_hostile_info_folder COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=info;${EXAMPLES}" -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=environments: is a folder, not a file" -P ${EXPECT})
add_test(NAME cli_hostile_deep_props COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${YORK_EXPLICIT}.tra;--lab;${YORK_EXPLICIT}.lab;--props;${CMAKE_CURRENT_SOURCE_DIR}/data/deep.props"
         -DEXIT=1 -DONE_LINE_STDERR=ON "-DSTDERR_REGEX=deep.props:2: property .*nested more than 1000 levels deep" -P ${EXPECT})
# A solve that would take hours (interval iteration on a cycle left with probability 1e-9) stops at
# --timeout with status cancelled, the bounds reached (they contain PRISM's 1/(2 - 1e-9)), and exit 3.
add_test(NAME cli_check_timeout COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${CMAKE_CURRENT_SOURCE_DIR}/data/slow.tra;--lab;${CMAKE_CURRENT_SOURCE_DIR}/data/slow.lab;-p;P=? [F \"goal\"];--method;ii;--max-iterations;100000000000;--timeout;0.3;--json"
         -DEXIT=3 "-DSTDOUT_REGEX=\"guarantee\": \"sound-bounds\".*\"status\": \"cancelled\"" -P ${EXPECT})
# A PRISM-language step bound of 2^31 - 1 steps (R=? [ C<=k ], whose values never settle) stops at --timeout
# too: status cancelled, an estimate, the steps taken as iterations, exit 3.
add_test(NAME cli_check_timeout_step_bound COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;${CMAKE_CURRENT_SOURCE_DIR}/data/flip.pm;-p;R=? [ C<=2147483647 ];--timeout;0.3;--json"
         -DEXIT=3 "-DSTDOUT_REGEX=\"guarantee\": \"estimate\".*\"status\": \"cancelled\".*\"method\": \"bounded-steps\"" -P ${EXPECT})
# carepath convert: the York model to DRN and back to PRISM's files; both read back to PRISM's value.
add_test(NAME cli_convert_to_drn COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=convert;--tra;${YORK_EXPLICIT}.tra;--lab;${YORK_EXPLICIT}.lab;--to;drn;-o;${CMAKE_CURRENT_BINARY_DIR}/converted/york.drn"
         -DEXIT=0 "-DSTDOUT_REGEX=wrote 1 file" -P ${EXPECT})
set_tests_properties(cli_convert_to_drn PROPERTIES FIXTURES_SETUP york_drn)
add_test(NAME cli_convert_drn_to_prism COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=convert;--drn;${CMAKE_CURRENT_BINARY_DIR}/converted/york.drn;--to;prism;-o;${CMAKE_CURRENT_BINARY_DIR}/converted/york"
         -DEXIT=0 "-DSTDOUT_REGEX=wrote 2 files" -P ${EXPECT})
set_tests_properties(cli_convert_drn_to_prism PROPERTIES FIXTURES_REQUIRED york_drn FIXTURES_SETUP york_prism)
add_test(NAME cli_check_converted_drn COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--drn;${CMAKE_CURRENT_BINARY_DIR}/converted/york.drn;-p;Pmax=? [F \"goal\"];--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715" -P ${EXPECT})
set_tests_properties(cli_check_converted_drn PROPERTIES FIXTURES_REQUIRED york_drn)
add_test(NAME cli_check_converted_prism COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
         "-DARGS=check;--tra;${CMAKE_CURRENT_BINARY_DIR}/converted/york.tra;--lab;${CMAKE_CURRENT_BINARY_DIR}/converted/york.lab;-p;Pmax=? [F \"goal\"];--json"
         -DEXIT=0 "-DSTDOUT_REGEX=\"value\": 0.98182528026715" -P ${EXPECT})
set_tests_properties(cli_check_converted_prism PROPERTIES FIXTURES_REQUIRED york_prism)
# Campaigns on 2 and 8 threads (the ThreadSanitizer preset runs these): the same counts as one thread.
foreach(threads 2 8)
  add_test(NAME cli_simulate_threads_${threads} COMMAND ${CMAKE_COMMAND} -DCOMMAND=${CLI}
           "-DARGS=simulate;${BUNGALOW};--uncertainty;0,0.5,1;--episodes;200;--threads;${threads};--json"
           -DEXIT=0 "-DSTDOUT_REGEX=\"threads\": ${threads}" -P ${EXPECT})
endforeach()
