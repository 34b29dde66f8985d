(controller (creature sims) (operators + abs)
  (dof a 1)
  (dof a 2))
