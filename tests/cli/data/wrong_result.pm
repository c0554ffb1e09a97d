dtmc
module m s : [0..1] init 0; [] s=0 -> 0.5:(s'=0) + 0.5:(s'=1); [] s=1 -> true; endmodule
