dtmc
module m x : [0..2] init 0;
  [] x<3 -> (x'=x+1);
endmodule
