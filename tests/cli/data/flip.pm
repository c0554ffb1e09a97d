// A DTMC flipping between two states every step, earning 1 a step: R=? [ C<=k ] is k, and never settles,
// so a huge k runs until --timeout (tests/cli/CMakeLists.txt, cli_check_timeout_step_bound).
dtmc

module flip
  s : [0..1] init 0;
  [] true -> (s'=1-s);
endmodule

rewards "steps"
  true : 1;
endrewards
