(* 2e12 time)
