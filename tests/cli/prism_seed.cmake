# The seed framework's Prism.py call, unchanged but for the executable:
#   prism <model> -pctl 'Pmax=? [F (end & s=final)]' -exportadv <model>.tra -exportmodel <model>.sta
# then the token after "Result:". PRISM -exact gives 98023046875/99837566668 = 0.9818252802671563 for this model.
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
configure_file(${MODEL} ${WORK}/Model_1.prism COPYONLY)
execute_process(COMMAND ${COMMAND} ${WORK}/Model_1.prism -pctl "Pmax=? [F (end & s=final)]" -exportadv ${WORK}/Model_1.tra
                        -exportmodel ${WORK}/Model_1.sta
                RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT code EQUAL 0)
  message(FATAL_ERROR "exit code ${code}\n${out}\n${err}")
endif()
if(NOT out MATCHES "\nResult: ([^ \n]+)")
  message(FATAL_ERROR "no 'Result:' line:\n${out}")
endif()
if(NOT CMAKE_MATCH_1 MATCHES "^0\\.98182528026715[0-9]*$")
  message(FATAL_ERROR "Result token '${CMAKE_MATCH_1}', expected 0.9818252802671563 (PRISM -exact)")
endif()
# The adversary: the policy's DTMC over the model's 9 states; the states file: PRISM's (end,s) valuations.
file(READ ${WORK}/Model_1.tra adversary)
if(NOT adversary MATCHES "^9 [0-9]+\n")
  message(FATAL_ERROR "adversary file does not start with '9 <transitions>':\n${adversary}")
endif()
file(READ ${WORK}/Model_1.sta states)
if(NOT states MATCHES "^# States\n\\(end,s\\)\n0:\\(false,0\\)\n")
  message(FATAL_ERROR "states file is not PRISM's:\n${states}")
endif()
