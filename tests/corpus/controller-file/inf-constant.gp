(controller (creature sims) (operators +)
  (dof a (+ 1 +inf.0)))
