(controller (creature sims) (operators +)
  (constants -1e400 5)
  (dof a 1))
